#include "agents/mission_resume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace roverloop::agents {
namespace {

using core::Time;

// What the history says of one job: per activity of its chain, when it started and
// ended (-1: not yet), and which rover's arm did it.
struct JobHistory {
  std::map<std::pair<int, int>, const proto::ExecutedActivity*> by_ref;  // (kind, index)

  const proto::ExecutedActivity* Find(proto::ActivityRef::Kind kind, int index) const {
    auto it = by_ref.find({static_cast<int>(kind), index});
    return it == by_ref.end() ? nullptr : it->second;
  }
};

}  // namespace

core::StatusOr<ResumedProblem> MakeResumedProblem(const core::RobotProblem& full, int rover,
                                                  const proto::PlanRequest& request) {
  if (rover < 0 || rover >= static_cast<int>(full.rovers.size())) {
    return core::Status::Error("rover = " + std::to_string(rover) + ": no such rover");
  }
  const Time now = request.time();
  ResumedProblem out;
  out.problem = full;
  core::RobotProblem& problem = out.problem;
  const size_t r = static_cast<size_t>(rover);
  core::RoverSpec& spec = problem.rovers[r];

  std::map<std::string, int> job_index;
  for (size_t j = 0; j < full.jobs.size(); ++j) job_index[full.jobs[j].name] = static_cast<int>(j);
  std::map<std::string, JobHistory> history;
  for (int k = 0; k < request.history_size(); ++k) {
    const proto::ExecutedActivity& done = request.history(k);
    if (!job_index.contains(done.activity().job())) {
      return core::Status::Error("plan_request.history[" + std::to_string(k) + "].activity.job = '" +
                                 done.activity().job() + "': not a job of the scenario");
    }
    history[done.activity().job()].by_ref[{static_cast<int>(done.activity().kind()), done.activity().index()}] =
        &done;
  }

  // The rover where it stands: at a site, or at a site of its own made for the purpose.
  if (request.has_state()) {
    const proto::Observation& state = request.state();
    spec.initial_level = std::clamp<int64_t>(state.battery_level(), 0, spec.battery_capacity);
    int at = -1;
    for (size_t s = 0; s < problem.sites.size(); ++s) {
      if (problem.sites[s].name == state.at_site()) at = static_cast<int>(s);
    }
    if (at < 0) {
      // Travel from here: to the nearest site, then on (an upper bound, so the triangle
      // inequality still holds).
      size_t nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (size_t s = 0; s < problem.sites.size(); ++s) {
        const double d = std::hypot(problem.sites[s].x - state.x(), problem.sites[s].y - state.y());
        if (d < best) {
          best = d;
          nearest = s;
        }
      }
      const size_t here = problem.sites.size();
      problem.sites.push_back({spec.name + "@t=" + std::to_string(now), state.x(), state.y()});
      for (size_t q = 0; q < problem.rovers.size(); ++q) {
        const core::RoverSpec& rs = problem.rovers[q];
        const Time drive = static_cast<Time>(std::ceil(best / rs.speed - 1e-9));
        const int64_t energy = static_cast<int64_t>(std::ceil(best * rs.energy_per_metre - 1e-9));
        auto& travel = problem.travel[q];
        auto& spend = problem.transport_energy[q];
        for (size_t s = 0; s < here; ++s) {
          travel[s].push_back(travel[s][nearest] + drive);
          spend[s].push_back(spend[s][nearest] + energy);
        }
        std::vector<Time> row(here + 1, 0);
        std::vector<int64_t> energy_row(here + 1, 0);
        for (size_t s = 0; s < here; ++s) {
          row[s] = travel[nearest][s] + drive;
          energy_row[s] = spend[nearest][s] + energy;
        }
        travel.push_back(std::move(row));
        spend.push_back(std::move(energy_row));
        // Its routes the same way, through the nearest site (the dispatcher drives them).
        if (q < problem.routes.size()) {
          auto& routes = problem.routes[q];
          const core::Vec2 at_nearest(problem.sites[nearest].x, problem.sites[nearest].y);
          auto through_nearest = [&](core::Route route, bool to_here) {
            route.length_m += best;
            route.drive_time += best / rs.speed;
            if (to_here) {
              route.via.push_back(at_nearest);
            } else {
              route.via.insert(route.via.begin(), at_nearest);
            }
            return route;
          };
          // To and from the nearest site itself: the straight line.
          core::Route straight;
          straight.length_m = best;
          straight.drive_time = best / rs.speed;
          for (size_t s = 0; s < here; ++s) {
            routes[s].push_back(s == nearest ? straight : through_nearest(routes[s][nearest], true));
          }
          std::vector<core::Route> out_of_here(here + 1);
          for (size_t s = 0; s < here; ++s) {
            out_of_here[s] = s == nearest ? straight : through_nearest(routes[nearest][s], false);
          }
          routes.push_back(std::move(out_of_here));
        }
      }
      at = static_cast<int>(here);
    }
    spec.depot = at;
  }

  for (int k = 0; k < request.jobs_size(); ++k) {
    auto it = job_index.find(request.jobs(k));
    if (it == job_index.end()) {
      return core::Status::Error("plan_request.jobs[" + std::to_string(k) + "] = '" + request.jobs(k) +
                                 "': not a job of the scenario");
    }
    const core::RobotJob& original = full.jobs[static_cast<size_t>(it->second)];
    const JobHistory& h = history[original.name];
    const int n = static_cast<int>(original.operations.size());
    if (h.Find(proto::ActivityRef::UNLOAD, n + 1) != nullptr) continue;  // delivered, or being
    // Operations done: the last process that ended.
    int done = 0;
    for (int i = n; i >= 1; --i) {
      const proto::ExecutedActivity* p = h.Find(proto::ActivityRef::PROCESS, i);
      if (p != nullptr && p->end() >= 0) {
        done = i;
        break;
      }
    }
    core::RobotJob job = original;
    auto site_of = [&](int operation) {  // the site of operation i (1-based)
      return full.facilities[static_cast<size_t>(original.operations[static_cast<size_t>(operation - 1)].facility)].site;
    };
    const proto::ExecutedActivity* load = h.Find(proto::ActivityRef::LOAD, done);
    const proto::ExecutedActivity* unload = done < n ? h.Find(proto::ActivityRef::UNLOAD, done + 1) : nullptr;
    if (unload != nullptr) {
      // In facility done+1: taken up after it, once its process is expected to end.
      const int next = done + 1;
      job.first_operation = next;
      job.origin = site_of(next);
      const proto::ExecutedActivity* process = h.Find(proto::ActivityRef::PROCESS, next);
      const Time processing = original.operations[static_cast<size_t>(next - 1)].processing;
      const Time unload_end = unload->end() >= 0 ? unload->end() : now + spec.unload_duration;
      const Time expected = (process != nullptr ? process->start() : unload_end) + processing;
      job.release = std::max<Time>(0, expected - now);
    } else if (load != nullptr && load->rover() == spec.name) {
      job.first_operation = done;
      job.on_board = true;
      job.origin = done == 0 ? original.origin : site_of(done);
    } else {
      job.first_operation = done;
      job.origin = done == 0 ? original.origin : site_of(done);
    }
    job.operations.assign(original.operations.begin() + job.first_operation, original.operations.end());
    problem.jobs[static_cast<size_t>(it->second)] = std::move(job);
    out.jobs.push_back(it->second);
  }
  return out;
}

}  // namespace roverloop::agents
