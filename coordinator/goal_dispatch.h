#pragma once
/// How the coordinator deals the jobs to the rovers (DESIGN.md, "Many rovers",
/// "Goals"):
///  - auction: a sequential single-item auction over the link. Each round the agents
///    whose plans changed since the last round (all of them in the first) bid for every
///    job not yet awarded (BidRequest -> BidReply: the cost of inserting the job into
///    their plan, agents/auction_plan.h); the lowest bid of all wins (makespan, then
///    total completion, then rover order, then job order); the winner commits it
///    (Award -> AwardReply). The others' plans did not change, so their bids stand:
///    only the winner bids again in the next round.
///  - round-robin: job j to rover j mod R.
///  - central: one joint plan over all rovers in the coordinator (core::SolveFleet,
///    the quality reference): its assignment is the deal, and its facility intervals
///    are what the rovers after each one plan around (DealCentral).
/// With one rover every rule gives it every job, and no message is sent.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/fleet_solve.h"
#include "core/robot_problem.h"
#include "core/status.h"
#include "proto/link.pb.h"
#include "proto/spa.pb.h"

namespace roverloop::coordinator {

using Dispatch = proto::TraceHeader::Dispatch;

/// "auction", "round-robin", "central".
std::string DispatchName(Dispatch dispatch);
/// The rule named `name` (as DispatchName); error naming the choices.
core::StatusOr<Dispatch> ParseDispatch(std::string_view name);

/// Job j to rover j mod `rovers`: per rover, its jobs in order.
std::vector<std::vector<int>> DealRoundRobin(int jobs, int rovers);

/// The central deal: the joint plan of core::SolveFleet.
struct CentralDeal {
  /// Per rover, its jobs (indices into problem.jobs) in job order.
  std::vector<std::vector<int>> jobs;
  /// Per rover, the facility reservations of the joint plan (DESIGN.md, "Shared
  /// facilities"): per process, from the end of the unload that brings the item to the
  /// end of the process, in job and operation order.
  std::vector<std::vector<proto::FacilityReservation>> reservations;
  /// Per rover, its activities in the joint plan: the plan its agent starts from.
  std::vector<std::vector<proto::PlannedActivity>> plans;
  /// The joint plan's makespan.
  core::Time makespan = 0;
};

/// Plans every job of `problem` over all its rovers with core::SolveFleet (seeded from
/// `seed`, its deterministic limits, no wall-clock cap), the trips back counted.
/// Errors: SolveFleet's (no joint plan), naming the central dispatch.
core::StatusOr<CentralDeal> DealCentral(const core::RobotProblem& problem, uint64_t seed);

/// Sends `requests[r]` to every rover r that has one, then takes each answer in rover
/// order (lockstep: nothing depends on which agent answers first). An entry is empty
/// where no request was sent, or holds the answer or why the link failed.
using ExchangeFn = std::function<std::vector<std::optional<core::StatusOr<proto::Envelope>>>(
    const std::vector<std::optional<proto::Envelope>>& requests)>;

/// What the auction needs of its caller.
struct AuctionHooks {
  /// Carries requests and answers (see ExchangeFn).
  ExchangeFn exchange;
  /// The call for bids to rover `rover` for `jobs` (job indices), given what it has
  /// won in this auction so far (`won`, in order).
  std::function<proto::Envelope(int rover, const std::vector<int>& won, const std::vector<int>& jobs)> call_for_bids;
  /// Commits `winning` (rover `rover`, job `job`); returns what the rover's plan became
  /// (the Award's answer), or the link's error.
  std::function<core::StatusOr<proto::Bid>(int rover, int job, const proto::Bid& winning)> commit;
  /// Receives each round's record; returning false stops the auction.
  std::function<bool(const proto::AuctionRecord&)> record;
};

/// The outcome of an auction.
struct AuctionOutcome {
  /// Per rover, the jobs it won, in award order.
  std::vector<std::vector<int>> won;
  /// Per rover, the makespan its plan became at its last award (0: it won nothing).
  std::vector<core::Time> makespan;
  /// Jobs no rover could take (every bid refused), in job order.
  std::vector<int> unawarded;
  /// Rovers whose link failed during the auction, with why; they won nothing more.
  std::vector<std::pair<int, std::string>> failed;
  int rounds = 0;
  /// Bids computed by agents (a cached bid is not counted again).
  int64_t bids = 0;
  /// False when `record` asked to stop.
  bool completed = true;
};

/// Auctions `jobs` (indices into `problem.jobs`) among `bidders` (rover indices, in
/// rover order) at time `time`, named by `names`.
AuctionOutcome RunAuction(const core::RobotProblem& problem, const std::vector<std::string>& names,
                          const std::vector<int>& jobs, const std::vector<int>& bidders, core::Time time,
                          const AuctionHooks& hooks);

}  // namespace roverloop::coordinator
