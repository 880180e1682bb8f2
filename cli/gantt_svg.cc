#include "cli/gantt_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <utility>
#include <vector>

#include "agents/activity_catalog.h"
#include "core/robot_problem.h"
#include "core/validator.h"

namespace roverloop::cli {
namespace {

using core::ActivityId;
using core::RobotActivity;
using core::RobotActivityKind;
using core::Time;

constexpr double kWidth = 1400.0;
constexpr double kLabelWidth = 150.0;
constexpr double kRightMargin = 30.0;
constexpr double kPlotWidth = kWidth - kLabelWidth - kRightMargin;
constexpr double kBarRowHeight = 30.0;
constexpr double kLoadRowHeight = 44.0;
constexpr double kBatteryRowHeight = 80.0;
constexpr double kRowGap = 8.0;

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", value);
  return buffer;
}

// Distinct colours for jobs: hues spaced by the golden angle, as #rrggbb.
std::string JobColour(int job) {
  const double hue = std::fmod(static_cast<double>(job) * 137.508, 360.0);
  const double s = 0.62, l = job % 2 == 0 ? 0.50 : 0.42;
  const double c = (1.0 - std::abs(2.0 * l - 1.0)) * s;
  const double h = hue / 60.0;
  const double x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (h < 1) { r = c; g = x; }
  else if (h < 2) { r = x; g = c; }
  else if (h < 3) { g = c; b = x; }
  else if (h < 4) { g = x; b = c; }
  else if (h < 5) { r = x; b = c; }
  else { r = c; b = x; }
  const double m = l - c / 2.0;
  char buffer[8];
  auto byte = [&](double v) { return static_cast<unsigned>(std::lround((v + m) * 255.0)); };
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", byte(r), byte(g), byte(b));
  return buffer;
}

// A tick step of 1, 2 or 5 x 10^k giving about `target` ticks over [0, span].
Time TickStep(Time span, int target) {
  Time step = 1;
  while (true) {
    for (Time m : {Time{1}, Time{2}, Time{5}}) {
      if (span / (step * m) <= target) return step * m;
    }
    step *= 10;
  }
}

// One schedule drawn in the chart: planned (faded when an executed one is shown) or
// executed (solid).
struct Layer {
  const core::Schedule* schedule = nullptr;
  bool faded = false;
  bool ran(ActivityId a) const { return schedule->start[static_cast<size_t>(a)] >= 0; }
};

class GanttWriter {
 public:
  GanttWriter(const core::RobotProblem& problem, const core::RobotModel& robot, std::vector<Layer> layers)
      : problem_(problem), robot_(robot), layers_(std::move(layers)) {
    for (const Layer& layer : layers_) horizon_ = std::max(horizon_, layer.schedule->makespan);
    horizon_ = std::max<Time>(horizon_, 1);
    scale_ = kPlotWidth / static_cast<double>(horizon_);
  }

  std::string Write(const std::string& title) {
    y_ = 46.0;
    for (size_t r = 0; r < problem_.rovers.size(); ++r) {
      ArmRow(static_cast<int>(r));
      LoadRow(static_cast<int>(r));
      BatteryRow(static_cast<int>(r));
    }
    for (size_t f = 0; f < problem_.facilities.size(); ++f) FacilityRow(static_cast<int>(f));
    const double plot_bottom = y_;
    Axis(plot_bottom);
    Legend(plot_bottom + 36.0);

    std::ostringstream out;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Number(kWidth) << "\" height=\""
        << Number(height_) << "\" viewBox=\"0 0 " << Number(kWidth) << " " << Number(height_)
        << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
    out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    out << "<text x=\"10\" y=\"22\" font-size=\"16\" font-weight=\"bold\">" << Escape(title) << "</text>\n";
    std::string subtitle = "makespan " + std::to_string(layers_[0].schedule->makespan);
    if (layers_.size() > 1) {
      subtitle = "planned makespan " + std::to_string(layers_[0].schedule->makespan) + " (faded), executed " +
                 std::to_string(layers_[1].schedule->makespan) + " (solid)";
    }
    out << "<text x=\"10\" y=\"38\" fill=\"#444\">" << Escape(subtitle) << "</text>\n";
    out << grid_.str() << body_.str() << "</svg>\n";
    return out.str();
  }

 private:
  double X(double t) const { return kLabelWidth + t * scale_; }

  void RowFrame(const std::string& label, double height) {
    body_ << "<rect x=\"" << Number(kLabelWidth) << "\" y=\"" << Number(y_) << "\" width=\"" << Number(kPlotWidth)
          << "\" height=\"" << Number(height) << "\" fill=\"#f7f7f7\" stroke=\"#ddd\"/>\n";
    body_ << "<text x=\"" << Number(kLabelWidth - 6) << "\" y=\"" << Number(y_ + height / 2 + 4)
          << "\" text-anchor=\"end\">" << Escape(label) << "</text>\n";
  }

  // A bar [start, end) in the job's colour: hollow and dashed when faded, solid (and
  // inset, so the planned outline stays visible around it) otherwise.
  void Bar(double top, double height, Time start, Time end, int job, const std::string& label,
           const std::string& tooltip, bool faded) {
    const double x = X(static_cast<double>(start));
    const double width = std::max(2.0, static_cast<double>(end - start) * scale_);
    const std::string colour = JobColour(job);
    const double inset = layers_.size() > 1 && !faded ? 3.0 : 0.0;
    body_ << "<rect x=\"" << Number(x) << "\" y=\"" << Number(top + inset) << "\" width=\"" << Number(width)
          << "\" height=\"" << Number(height - 2 * inset) << "\"";
    if (faded) {
      body_ << " fill=\"" << colour << "\" fill-opacity=\"0.15\" stroke=\"" << colour
            << "\" stroke-dasharray=\"3,2\"";
    } else {
      body_ << " fill=\"" << colour << "\" stroke=\"white\" stroke-width=\"0.5\"";
    }
    body_ << "><title>" << Escape(tooltip) << "</title></rect>\n";
    // The label only where it fits (about 6 px a character).
    if (!label.empty() && !faded && width > 6.0 * static_cast<double>(label.size()) + 4.0) {
      body_ << "<text x=\"" << Number(x + width / 2) << "\" y=\"" << Number(top + height / 2 + 4)
            << "\" text-anchor=\"middle\" fill=\"white\" font-size=\"10\">" << Escape(label) << "</text>\n";
    }
  }

  std::string ActivityLabel(ActivityId a) const {
    const RobotActivity& info = robot_.activities[static_cast<size_t>(a)];
    const std::string& name = robot_.model.activities[static_cast<size_t>(a)].name;
    const std::string& job = problem_.jobs[static_cast<size_t>(info.job)].name;
    return name.size() > job.size() + 1 ? name.substr(job.size() + 1) : name;  // "L0", "U2", "P1"
  }

  std::string Tooltip(ActivityId a, Time start, Time end, bool faded) const {
    const RobotActivity& info = robot_.activities[static_cast<size_t>(a)];
    std::string text = robot_.model.activities[static_cast<size_t>(a)].name + " " +
                       core::RobotActivityKindName(info.kind) + " at " +
                       problem_.sites[static_cast<size_t>(info.site)].name + " [" + std::to_string(start) + ", " +
                       std::to_string(end) + ")";
    if (layers_.size() > 1) text += faded ? " planned" : " executed";
    return text;
  }

  Time End(const Layer& layer, ActivityId a) const {
    return layer.schedule->start[static_cast<size_t>(a)] + robot_.model.activities[static_cast<size_t>(a)].duration;
  }

  // The rover's arm activities that ran in `layer`, in order of start (then end, id).
  std::vector<ActivityId> ArmSequence(const Layer& layer, int rover) const {
    std::vector<ActivityId> arm;
    for (size_t a = 0; a < robot_.activities.size(); ++a) {
      const RobotActivity& info = robot_.activities[a];
      if (info.kind != RobotActivityKind::kProcess && info.rover == rover &&
          layer.ran(static_cast<ActivityId>(a))) {
        arm.push_back(static_cast<ActivityId>(a));
      }
    }
    std::stable_sort(arm.begin(), arm.end(), [&](ActivityId a, ActivityId b) {
      const Time sa = layer.schedule->start[static_cast<size_t>(a)], sb = layer.schedule->start[static_cast<size_t>(b)];
      return sa != sb ? sa < sb : End(layer, a) < End(layer, b);
    });
    return arm;
  }

  void ArmRow(int rover) {
    const core::RoverSpec& spec = problem_.rovers[static_cast<size_t>(rover)];
    RowFrame("arm " + spec.name, kBarRowHeight);
    const auto& travel = problem_.travel[static_cast<size_t>(rover)];
    for (const Layer& layer : layers_) {
      // Trips: a thin grey bar from the end of each arm activity for the travel time
      // to the next one's site (from the depot at time 0 before the first).
      int site = spec.depot;
      Time free_at = 0;
      for (ActivityId a : ArmSequence(layer, rover)) {
        const int next = robot_.activities[static_cast<size_t>(a)].site;
        const Time trip = travel[static_cast<size_t>(site)][static_cast<size_t>(next)];
        if (trip > 0) {
          body_ << "<rect x=\"" << Number(X(static_cast<double>(free_at))) << "\" y=\""
                << Number(y_ + kBarRowHeight - 7) << "\" width=\"" << Number(static_cast<double>(trip) * scale_)
                << "\" height=\"4\" fill=\"#999\" stroke=\"white\" stroke-width=\"0.6\"" << (layer.faded ? " fill-opacity=\"0.35\"" : "")
                << "><title>travel " << Escape(problem_.sites[static_cast<size_t>(site)].name) << " -&gt; "
                << Escape(problem_.sites[static_cast<size_t>(next)].name) << " [" << free_at << ", "
                << free_at + trip << ")</title></rect>\n";
        }
        site = next;
        free_at = End(layer, a);
      }
      for (ActivityId a : ArmSequence(layer, rover)) {
        const Time start = layer.schedule->start[static_cast<size_t>(a)];
        Bar(y_ + 3, kBarRowHeight - 11, start, End(layer, a), robot_.activities[static_cast<size_t>(a)].job,
            ActivityLabel(a), Tooltip(a, start, End(layer, a), layer.faded), layer.faded);
      }
    }
    y_ += kBarRowHeight + kRowGap;
  }

  void LoadRow(int rover) {
    const core::RoverSpec& spec = problem_.rovers[static_cast<size_t>(rover)];
    const double height = kLoadRowHeight;
    RowFrame("carried " + spec.name, height);
    const double top = y_ + 6, bottom = y_ + height - 4;
    const double unit = (bottom - top) / std::max(1, spec.capacity);
    body_ << "<line x1=\"" << Number(kLabelWidth) << "\" y1=\"" << Number(top) << "\" x2=\""
          << Number(kLabelWidth + kPlotWidth) << "\" y2=\"" << Number(top)
          << "\" stroke=\"#c0392b\" stroke-dasharray=\"5,3\"/>\n";
    body_ << "<text x=\"" << Number(kLabelWidth + kPlotWidth + 3) << "\" y=\"" << Number(top + 4)
          << "\" font-size=\"9\" fill=\"#c0392b\">C=" << spec.capacity << "</text>\n";
    const core::CumulativeResource& capacity =
        robot_.model.cumulative_resources[static_cast<size_t>(robot_.capacity[static_cast<size_t>(rover)])];
    for (const Layer& layer : layers_) {
      // Items carried: +1 at each leg's start(L), -1 at its end(U).
      auto time_of = [&](core::PointId p) {
        const ActivityId a = core::ActivityOf(p);
        return core::IsStart(p) ? layer.schedule->start[static_cast<size_t>(a)] : End(layer, a);
      };
      std::vector<std::pair<Time, int>> changes;
      for (const core::ResourceUse& use : capacity.uses) {
        if (!layer.ran(core::ActivityOf(use.from)) || !layer.ran(core::ActivityOf(use.to))) continue;
        changes.emplace_back(time_of(use.from), static_cast<int>(use.amount));
        changes.emplace_back(time_of(use.to), -static_cast<int>(use.amount));
      }
      std::sort(changes.begin(), changes.end());
      std::string path = "M" + Number(X(0)) + "," + Number(bottom);
      int carried = 0;
      for (size_t i = 0; i < changes.size();) {
        const Time t = changes[i].first;
        for (; i < changes.size() && changes[i].first == t; ++i) carried += changes[i].second;
        path += " H" + Number(X(static_cast<double>(t))) + " V" + Number(bottom - carried * unit);
      }
      path += " H" + Number(X(static_cast<double>(layer.schedule->makespan)));
      body_ << "<path d=\"" << path << "\" fill=\"none\" stroke=\"#2c3e50\" stroke-width=\""
            << (layer.faded ? "1" : "1.6") << "\"" << (layer.faded ? " stroke-opacity=\"0.45\" stroke-dasharray=\"4,2\"" : "")
            << "/>\n";
    }
    y_ += height + kRowGap;
  }

  void BatteryRow(int rover) {
    const core::RoverSpec& spec = problem_.rovers[static_cast<size_t>(rover)];
    const core::Reservoir& battery =
        robot_.model.reservoirs[static_cast<size_t>(robot_.battery[static_cast<size_t>(rover)])];
    const double height = kBatteryRowHeight;
    RowFrame("battery " + spec.name, height);
    const double top = y_ + 6, bottom = y_ + height - 4;
    const double full = static_cast<double>(std::max<int64_t>(1, battery.ceiling));
    auto level_y = [&](double level) { return bottom - (bottom - top) * level / full; };
    const std::pair<int64_t, const char*> lines[] = {{battery.ceiling, "#7f8c8d"}, {battery.floor, "#c0392b"}};
    for (const auto& [level, colour] : lines) {
      body_ << "<line x1=\"" << Number(kLabelWidth) << "\" y1=\"" << Number(level_y(static_cast<double>(level)))
            << "\" x2=\"" << Number(kLabelWidth + kPlotWidth) << "\" y2=\""
            << Number(level_y(static_cast<double>(level))) << "\" stroke=\"" << colour
            << "\" stroke-dasharray=\"5,3\"/>\n";
      body_ << "<text x=\"" << Number(kLabelWidth + kPlotWidth + 3) << "\" y=\""
            << Number(level_y(static_cast<double>(level)) + 3) << "\" font-size=\"9\" fill=\"" << colour << "\">"
            << level << "</text>\n";
    }
    for (const Layer& layer : layers_) {
      bool all_ran = true;
      for (size_t a = 0; a < robot_.activities.size(); ++a) all_ran = all_ran && layer.ran(static_cast<ActivityId>(a));
      if (!all_ran) continue;
      // The exact level: from each level, a linear rise at the charge rate until the
      // ceiling, flat there, then the drop of the next consumption.
      const double rate = static_cast<double>(battery.production_per_unit);
      const double ceiling = static_cast<double>(battery.ceiling);
      double t = 0.0, level = static_cast<double>(battery.initial);
      std::string path = "M" + Number(X(0)) + "," + Number(level_y(level));
      auto charge_until = [&](double until) {
        if (until <= t) return;
        if (rate > 0 && level < ceiling) {
          const double saturated = t + (ceiling - level) / rate;
          if (saturated < until) {
            path += " L" + Number(X(saturated)) + "," + Number(level_y(ceiling));
            level = ceiling;
          } else {
            level += rate * (until - t);
          }
        }
        path += " L" + Number(X(until)) + "," + Number(level_y(level));
        t = until;
      };
      for (const core::ReservoirLevel& after : core::CalcReservoirLevels(robot_.model, battery, *layer.schedule)) {
        charge_until(static_cast<double>(std::max<Time>(0, after.time)));
        level = static_cast<double>(after.level);
        path += " V" + Number(level_y(level));
      }
      charge_until(static_cast<double>(layer.schedule->makespan));
      body_ << "<path d=\"" << path << "\" fill=\"none\" stroke=\"#27ae60\" stroke-width=\""
            << (layer.faded ? "1" : "1.6") << "\""
            << (layer.faded ? " stroke-opacity=\"0.5\" stroke-dasharray=\"4,2\"" : "") << "/>\n";
    }
    y_ += height + kRowGap;
  }

  void FacilityRow(int facility) {
    RowFrame(problem_.facilities[static_cast<size_t>(facility)].name, kBarRowHeight);
    for (const Layer& layer : layers_) {
      for (size_t a = 0; a < robot_.activities.size(); ++a) {
        const RobotActivity& info = robot_.activities[a];
        const ActivityId id = static_cast<ActivityId>(a);
        if (info.kind != RobotActivityKind::kProcess || info.facility != facility || !layer.ran(id)) continue;
        const Time start = layer.schedule->start[a];
        Bar(y_ + 3, kBarRowHeight - 6, start, End(layer, id), info.job,
            problem_.jobs[static_cast<size_t>(info.job)].name + "." + ActivityLabel(id),
            Tooltip(id, start, End(layer, id), layer.faded), layer.faded);
      }
    }
    y_ += kBarRowHeight + kRowGap;
  }

  void Axis(double plot_bottom) {
    const Time step = TickStep(horizon_, 14);
    const double axis = plot_bottom + 2;
    body_ << "<line x1=\"" << Number(kLabelWidth) << "\" y1=\"" << Number(axis) << "\" x2=\""
          << Number(kLabelWidth + kPlotWidth) << "\" y2=\"" << Number(axis) << "\" stroke=\"#333\"/>\n";
    for (Time t = 0; t <= horizon_; t += step) {
      const double x = X(static_cast<double>(t));
      grid_ << "<line x1=\"" << Number(x) << "\" y1=\"46\" x2=\"" << Number(x) << "\" y2=\"" << Number(axis)
            << "\" stroke=\"#e4e4e4\"/>\n";
      body_ << "<line x1=\"" << Number(x) << "\" y1=\"" << Number(axis) << "\" x2=\"" << Number(x) << "\" y2=\""
            << Number(axis + 5) << "\" stroke=\"#333\"/>\n";
      body_ << "<text x=\"" << Number(x) << "\" y=\"" << Number(axis + 17) << "\" text-anchor=\"middle\">" << t
            << "</text>\n";
    }
    // The makespan of each layer as a vertical line over all rows.
    for (const Layer& layer : layers_) {
      const double x = X(static_cast<double>(layer.schedule->makespan));
      body_ << "<line x1=\"" << Number(x) << "\" y1=\"46\" x2=\"" << Number(x) << "\" y2=\"" << Number(axis)
            << "\" stroke=\"#8e44ad\" stroke-width=\"1.2\"" << (layer.faded ? " stroke-dasharray=\"4,3\"" : "")
            << "><title>makespan " << layer.schedule->makespan << "</title></line>\n";
    }
    body_ << "<text x=\"" << Number(kLabelWidth - 6) << "\" y=\"" << Number(axis + 17)
          << "\" text-anchor=\"end\" fill=\"#444\">time</text>\n";
  }

  void Legend(double top) {
    double x = kLabelWidth, y = top;
    body_ << "<text x=\"" << Number(kLabelWidth - 6) << "\" y=\"" << Number(y + 9)
          << "\" text-anchor=\"end\" fill=\"#444\">jobs</text>\n";
    for (size_t j = 0; j < problem_.jobs.size(); ++j) {
      const std::string& name = problem_.jobs[j].name;
      const double width = 18.0 + 6.5 * static_cast<double>(name.size()) + 12.0;
      if (x + width > kLabelWidth + kPlotWidth) {
        x = kLabelWidth;
        y += 18.0;
      }
      body_ << "<rect x=\"" << Number(x) << "\" y=\"" << Number(y) << "\" width=\"12\" height=\"12\" fill=\""
            << JobColour(static_cast<int>(j)) << "\"/>\n";
      body_ << "<text x=\"" << Number(x + 16) << "\" y=\"" << Number(y + 10) << "\">" << Escape(name) << "</text>\n";
      x += width;
    }
    y += 24.0;
    body_ << "<text x=\"" << Number(kLabelWidth) << "\" y=\"" << Number(y)
          << "\" fill=\"#666\" font-size=\"10\">grey bars under the arm: travel; "
             "carried: items on board (red dashed: capacity C); battery: level (red dashed: floor, grey "
             "dashed: ceiling); purple: makespan"
          << (layers_.size() > 1 ? "; faded/dashed: planned, solid: executed" : "") << "</text>\n";
    height_ = y + 14.0;
  }

  const core::RobotProblem& problem_;
  const core::RobotModel& robot_;
  std::vector<Layer> layers_;
  Time horizon_ = 0;
  double scale_ = 1.0;
  double y_ = 0.0;
  double height_ = 0.0;
  std::ostringstream grid_;
  std::ostringstream body_;
};

}  // namespace

std::string MakeGanttSvg(const core::RobotProblem& problem, const core::RobotModel& robot,
                         const core::Schedule& planned, const core::Schedule* executed, const std::string& title) {
  std::vector<Layer> layers = {{&planned, executed != nullptr}};
  if (executed != nullptr) layers.push_back({executed, false});
  GanttWriter writer(problem, robot, std::move(layers));
  return writer.Write(title.empty() ? problem.name : title);
}

std::optional<RoverRun> MakeRoverRun(const core::RobotProblem& problem, int rover, const proto::AgentReport& report) {
  // The jobs the agent holds now, then those it finished before it was resumed (a
  // rover that took over jobs reports its earlier activities too, under their names).
  std::vector<int> jobs;
  auto add_job = [&](const std::string& name) {
    for (size_t j = 0; j < problem.jobs.size(); ++j) {
      if (problem.jobs[j].name == name && std::find(jobs.begin(), jobs.end(), static_cast<int>(j)) == jobs.end()) {
        jobs.push_back(static_cast<int>(j));
      }
    }
  };
  for (const std::string& name : report.jobs()) add_job(name);
  for (const proto::ActivityReport& a : report.activities()) add_job(a.activity().job());
  if (jobs.empty()) return std::nullopt;
  core::StatusOr<core::RobotProblem> own = core::MakeRoverProblem(problem, rover, jobs);
  if (!own.ok()) return std::nullopt;
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*own);
  if (!robot.ok()) return std::nullopt;
  RoverRun run{std::move(own).value(), std::move(robot).value(), {}, {}, {}};
  const agents::ActivityCatalog catalog(run.problem, run.robot);
  const size_t n = run.robot.activities.size();
  run.planned.start.assign(n, -1);
  run.executed.start.assign(n, -1);
  run.reported.assign(n, -1);
  for (int k = 0; k < report.activities_size(); ++k) {
    const proto::ActivityReport& a = report.activities(k);
    const std::optional<ActivityId> id = catalog.Find(a.activity());
    if (!id) return std::nullopt;
    run.reported[static_cast<size_t>(*id)] = k;
    run.planned.start[static_cast<size_t>(*id)] = a.planned_start();
    run.executed.start[static_cast<size_t>(*id)] = a.actual_start() >= 0 ? a.actual_start() : a.scheduled_start();
  }
  run.planned.makespan = core::CalcMakespan(run.robot.model, run.planned.start);
  run.executed.makespan = core::CalcMakespan(run.robot.model, run.executed.start);
  return run;
}

}  // namespace roverloop::cli
