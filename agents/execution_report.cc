#include "agents/execution_report.h"

#include <sstream>

namespace roverloop::agents {
namespace {

std::string TimeText(core::Time t) { return t < 0 ? "-" : std::to_string(t); }

}  // namespace

int ExecutionReport::CountSucceededRepairs() const {
  int count = 0;
  for (const proto::RepairRecord& r : repairs) count += r.succeeded() ? 1 : 0;
  return count;
}

std::string ExecutionReport::ToText() const {
  std::ostringstream out;
  out << "rover " << rover << ": " << (done ? "done" : failed ? "failed" : "running")
      << ", makespan planned " << planned_makespan << " actual " << actual_makespan << "\n";
  if (failed) out << "  failure: " << failure << "\n";
  for (const ActivityExecution& a : activities) {
    out << "  " << a.name << " planned [" << a.planned_start << ", " << a.planned_end
        << ") actual [" << TimeText(a.actual_start) << ", " << TimeText(a.actual_end) << ")\n";
  }
  for (const proto::Event& e : events) out << "  event at " << e.time() << ": " << e.ShortDebugString() << "\n";
  for (const proto::RepairRecord& r : repairs) {
    out << "  repair at " << r.time() << " ("
        << (r.strategy() == proto::RepairRecord::GLOBAL ? "global" : "local") << ") " << r.cause()
        << ": " << (r.succeeded() ? "ok" : "failed") << ", makespan " << r.makespan_before()
        << " -> " << r.makespan_after() << ", work " << r.work();
    if (!r.failure().empty()) out << ", " << r.failure();
    out << "\n";
  }
  out << "  propagations without repair: " << propagations << "\n";
  return out.str();
}

}  // namespace roverloop::agents
