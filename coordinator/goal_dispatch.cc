#include "coordinator/goal_dispatch.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "core/random.h"

namespace roverloop::coordinator {

std::string DispatchName(Dispatch dispatch) {
  switch (dispatch) {
    case proto::TraceHeader::ROUND_ROBIN:
      return "round-robin";
    case proto::TraceHeader::CENTRAL:
      return "central";
    default:
      return "auction";
  }
}

core::StatusOr<Dispatch> ParseDispatch(std::string_view name) {
  for (Dispatch d : {proto::TraceHeader::AUCTION, proto::TraceHeader::ROUND_ROBIN, proto::TraceHeader::CENTRAL}) {
    if (name == DispatchName(d)) return d;
  }
  return core::Status::Error("--dispatch '" + std::string(name) + "': expected auction, round-robin or central");
}

std::vector<std::vector<int>> DealRoundRobin(int jobs, int rovers) {
  std::vector<std::vector<int>> dealt(static_cast<size_t>(std::max(rovers, 0)));
  if (rovers <= 0) return dealt;
  for (int j = 0; j < jobs; ++j) dealt[static_cast<size_t>(j % rovers)].push_back(j);
  return dealt;
}

core::StatusOr<CentralDeal> DealCentral(const core::RobotProblem& problem, uint64_t seed) {
  core::FleetSolveOptions options;
  options.seed = core::Prng::SeedFor(seed, "central");
  options.items_wait_at_facilities = false;
  core::StatusOr<core::FleetPlan> plan = core::SolveFleet(problem, options);
  if (!plan.ok()) return core::Status::Error("the central dispatch found no joint plan: " + plan.status().message());
  CentralDeal deal;
  deal.jobs.resize(problem.rovers.size());
  deal.reservations.resize(problem.rovers.size());
  deal.plans.resize(problem.rovers.size());
  deal.makespan = plan->makespan;
  const core::RobotModel& robot = plan->robot;
  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    const size_t r = static_cast<size_t>(plan->job_rover[j]);
    deal.jobs[r].push_back(static_cast<int>(j));
    const std::vector<core::ActivityId>& chain = robot.job_activities[j];
    for (core::ActivityId a : chain) {
      const core::RobotActivity& info = robot.activities[static_cast<size_t>(a)];
      proto::PlannedActivity& planned = deal.plans[r].emplace_back();
      proto::ActivityRef* ref = planned.mutable_activity();
      ref->set_job(problem.jobs[j].name);
      ref->set_kind(info.kind == core::RobotActivityKind::kLoad     ? proto::ActivityRef::LOAD
                    : info.kind == core::RobotActivityKind::kUnload ? proto::ActivityRef::UNLOAD
                                                                    : proto::ActivityRef::PROCESS);
      ref->set_index(info.operation + 1);
      planned.set_start(plan->schedule.start[static_cast<size_t>(a)]);
      planned.set_end(planned.start() + robot.model.activities[static_cast<size_t>(a)].duration);
    }
    for (size_t k = 1; k < chain.size(); ++k) {
      const core::RobotActivity& info = robot.activities[static_cast<size_t>(chain[k])];
      if (info.kind != core::RobotActivityKind::kProcess || info.facility < 0) continue;
      const size_t unload = static_cast<size_t>(chain[k - 1]);
      const size_t process = static_cast<size_t>(chain[k]);
      proto::FacilityReservation& res = deal.reservations[r].emplace_back();
      res.set_facility(problem.facilities[static_cast<size_t>(info.facility)].name);
      res.set_rover(problem.rovers[r].name);
      res.set_job(problem.jobs[j].name);
      res.set_operation(info.operation + 1);
      res.set_from(plan->schedule.start[unload] + robot.model.activities[unload].duration);
      res.set_to(plan->schedule.start[process] + robot.model.activities[process].duration);
    }
  }
  return deal;
}

AuctionOutcome RunAuction(const core::RobotProblem& problem, const std::vector<std::string>& names,
                          const std::vector<int>& jobs, const std::vector<int>& bidders, core::Time time,
                          const AuctionHooks& hooks) {
  AuctionOutcome out;
  out.won.resize(names.size());
  out.makespan.assign(names.size(), 0);
  std::vector<int> open = jobs;
  std::set<int> live(bidders.begin(), bidders.end());
  std::set<int> stale = live;  // rovers whose plans changed: they bid again
  std::map<std::pair<int, int>, proto::Bid> bids;  // (rover, job) -> its standing bid
  auto position = [&](int job) { return std::find(jobs.begin(), jobs.end(), job) - jobs.begin(); };
  auto fail = [&](int rover, const std::string& why) {
    out.failed.emplace_back(rover, why);
    live.erase(rover);
  };
  while (!open.empty() && !live.empty()) {
    ++out.rounds;
    proto::AuctionRecord record;
    record.set_time(time);
    record.set_round(out.rounds);
    std::vector<std::optional<proto::Envelope>> requests(names.size());
    for (int r : stale) {
      if (live.contains(r)) requests[static_cast<size_t>(r)] = hooks.call_for_bids(r, out.won[static_cast<size_t>(r)], open);
    }
    std::vector<std::optional<core::StatusOr<proto::Envelope>>> answers = hooks.exchange(requests);
    for (int r : stale) {
      if (!live.contains(r)) continue;
      std::optional<core::StatusOr<proto::Envelope>>& answer = answers[static_cast<size_t>(r)];
      if (!answer || !answer->ok()) {
        fail(r, answer ? answer->status().message() : "no answer to the call for bids");
        continue;
      }
      // What came over the link is input: one bid per job asked, for those jobs.
      const proto::BidReply& reply = (*answer)->bid_reply();
      if (reply.bids_size() != static_cast<int>(open.size())) {
        fail(r, "rover '" + names[static_cast<size_t>(r)] + "' sent " + std::to_string(reply.bids_size()) +
                    " bids for " + std::to_string(open.size()) + " jobs");
        continue;
      }
      for (size_t k = 0; k < open.size(); ++k) {
        proto::Bid bid = reply.bids(static_cast<int>(k));
        bid.set_rover(names[static_cast<size_t>(r)]);
        bid.set_job(problem.jobs[static_cast<size_t>(open[k])].name);
        *record.add_bids() = bid;
        bids[{r, open[k]}] = std::move(bid);
        ++out.bids;
      }
    }
    // The lowest standing bid: makespan, total completion, rover order, job order.
    std::optional<std::tuple<int64_t, int64_t, int, int64_t>> best;
    int winner = -1;
    int job = -1;
    for (int r : live) {
      for (int j : open) {
        auto it = bids.find({r, j});
        if (it == bids.end() || !it->second.ok()) continue;
        const auto key = std::make_tuple(it->second.makespan(), it->second.total_completion(), r, position(j));
        if (!best || key < *best) {
          best = key;
          winner = r;
          job = j;
        }
      }
    }
    if (winner < 0) break;  // nobody can take what is left
    const proto::Bid& winning = bids.at({winner, job});
    record.set_job(winning.job());
    record.set_winner(winning.rover());
    core::StatusOr<proto::Bid> committed = hooks.commit(winner, job, winning);
    if (!committed.ok()) {
      fail(winner, committed.status().message());
    } else {
      record.set_committed_makespan(committed->makespan());
      record.set_committed_total_completion(committed->total_completion());
      out.won[static_cast<size_t>(winner)].push_back(job);
      out.makespan[static_cast<size_t>(winner)] = committed->makespan();
      open.erase(std::find(open.begin(), open.end(), job));
    }
    stale = {winner};
    if (hooks.record && !hooks.record(record)) {
      out.completed = false;
      return out;
    }
  }
  out.unawarded = open;
  std::sort(out.unawarded.begin(), out.unawarded.end());
  return out;
}

}  // namespace roverloop::coordinator
