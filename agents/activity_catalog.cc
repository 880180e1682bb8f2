#include "agents/activity_catalog.h"

namespace roverloop::agents {

std::optional<core::ActivityId> ActivityCatalog::Find(const proto::ActivityRef& ref) const {
  const int job = FindJob(ref.job());
  if (job < 0) return std::nullopt;
  const auto& chain = robot_->job_activities[static_cast<size_t>(job)];
  const core::RobotJob& info = problem_->jobs[static_cast<size_t>(job)];
  // A job taken up part-way starts at L_first (or at U_{first+1} when its item is on
  // board): positions count from there.
  const int first = info.first_operation;
  const int n = first + static_cast<int>(info.operations.size());
  const int skipped = 3 * first + (info.on_board ? 1 : 0);
  const int i = ref.index();
  // Chain order: L0, U_1, P_1, L_1, ..., U_n, P_n, L_n, U_end.
  int position = -1;
  switch (ref.kind()) {
    case proto::ActivityRef::LOAD:
      if (i >= 0 && i <= n) position = 3 * i - skipped;
      break;
    case proto::ActivityRef::UNLOAD:
      if (i >= 1 && i <= n + 1) position = 3 * i - 2 - skipped;
      break;
    case proto::ActivityRef::PROCESS:
      if (i >= 1 && i <= n) position = 3 * i - 1 - skipped;
      break;
    default:
      break;
  }
  if (position < 0 || position >= static_cast<int>(chain.size())) return std::nullopt;
  return chain[static_cast<size_t>(position)];
}

proto::ActivityRef ActivityCatalog::RefOf(core::ActivityId a) const {
  const core::RobotActivity& info = robot_->activities[static_cast<size_t>(a)];
  proto::ActivityRef ref;
  ref.set_job(problem_->jobs[static_cast<size_t>(info.job)].name);
  switch (info.kind) {
    case core::RobotActivityKind::kLoad:
      ref.set_kind(proto::ActivityRef::LOAD);
      ref.set_index(info.operation + 1);  // L0 has operation -1
      break;
    case core::RobotActivityKind::kUnload:
      ref.set_kind(proto::ActivityRef::UNLOAD);
      ref.set_index(info.operation + 1);  // U_end has operation n
      break;
    case core::RobotActivityKind::kProcess:
      ref.set_kind(proto::ActivityRef::PROCESS);
      ref.set_index(info.operation + 1);
      break;
  }
  return ref;
}

int ActivityCatalog::FindJob(const std::string& name) const {
  for (size_t j = 0; j < problem_->jobs.size(); ++j) {
    if (problem_->jobs[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

int ActivityCatalog::FindSite(const std::string& name) const {
  for (size_t s = 0; s < problem_->sites.size(); ++s) {
    if (problem_->sites[s].name == name) return static_cast<int>(s);
  }
  return -1;
}

int ActivityCatalog::FindFacility(const std::string& name) const {
  for (size_t f = 0; f < problem_->facilities.size(); ++f) {
    if (problem_->facilities[f].name == name) return static_cast<int>(f);
  }
  return -1;
}

}  // namespace roverloop::agents
