#pragma once
/// A first schedule that scales: a fixed-time schedule by serial schedule generation,
/// then chaining into a partial order schedule ("solve and robustify": Policella, Oddi,
/// Smith & Cesta 2004/2007, "From precedence constraint posting to partial order
/// schedules"). ESTA's first pass on one resource with thousands of activities posts
/// about n^2/8 precedences; this posts one chain per resource, O(n log n) in all.

#include <chrono>
#include <cstdint>
#include <vector>

#include "core/model.h"
#include "core/partial_order_schedule.h"
#include "core/status.h"

namespace roverloop::core {

struct ChainingOptions {
  /// On a unary resource without transitions, how many gaps of its sequence are tried
  /// for an activity before it is appended at the end (a gap test is O(1); the cap keeps
  /// a placement O(log n) on long sequences).
  int max_gap_scan = 32;
  /// A wall-clock safety cap: past it the serial schedule stops with an error.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// Serial schedule generation over the whole Model: activities are placed one by one,
/// each at its earliest time that is feasible against everything placed so far, and
/// never moved again. An activity is eligible once every activity that must precede it
/// (a minimum lag >= 0 from one of its points, or a maximum lag <= 0 into one) is
/// placed; among the eligible ones the next is the one of least earliest start, and on
/// a unary resource with setups the one it can start first after the resource's last
/// activity (the nearest feasible: the robot arm's greedy rule). Per resource:
///  - temporal constraints: minimum lags from placed points raise the start, maximum lags
///    to placed points cap it; a cap below the earliest feasible time fails (RCPSP/max
///    may fail here; ESTA is then the way to a schedule);
///  - unary resources: the first of max_gap_scan gaps of the sequence that holds the
///    activity with its setups on both sides, else the end; a resource that pays a
///    reservoir's transitions is only appended to (a transition's energy is spent at
///    its departure, which an insertion would change for everything after it);
///  - cumulative resources: a step profile; a use whose end belongs to an activity not
///    yet placed holds its units from its start on, until that activity is placed. An
///    activity whose open use does not fit waits until some use of that resource ends;
///  - reservoirs: consumptions only at points of activities of their transition
///    resource (the robot's battery). An activity starts once the level covers its own
///    consumptions and the dearest transition to any activity still to come on the
///    resource (spent at its end), waiting to recharge as needed.
/// Error, naming the reason, when some activity cannot be placed, the model has a shape
/// this does not handle (a reservoir consumption off its transition resource, a negative
/// consumption, two uses of one cumulative resource by one activity), or the deadline
/// passed.
StatusOr<Schedule> MakeSerialSchedule(const Model& model, const ChainingOptions& options = {});

/// Chaining: precedences satisfied by `schedule` that order every resource of `model`:
///  - each unary resource: its activities in order of start (then end, then id), each
///    consecutive pair x, y as end(x) + setup(x, y) <= start(y);
///  - each cumulative resource of capacity C: its uses in order of start are placed on
///    C chains, a use of `amount` units on that many chains whose last use ended by its
///    start (the latest-ending first), and after the last use of each (to -> from).
/// Reservoirs get none (ChainSchedule adds what they need).
/// Precondition: `schedule` has one start per activity of `model`.
std::vector<Precedence> MakeChainPrecedences(const Model& model, const Schedule& schedule);

/// Posts on `pos` (the partial order of `schedule`'s model, with no solver precedence
/// yet) the chains of `schedule`, then, when the earliest-start schedule would take a
/// reservoir below its floor, a wait `t(k) - t(j) >= schedule's t(k) - t(j)` from each
/// consumption j to the next one k wherever k would come earlier than in `schedule`
/// (the level only rises with the time between consumptions, so it then stays at or
/// above `schedule`'s). The earliest-start schedule then satisfies every resource and
/// starts no activity later than `schedule`. With `horizon_margin` >= 0 the horizon is
/// lowered to `schedule`'s makespan times (1 + margin), as IFLAT does after a first
/// schedule. Linear in the network's size (every bound moves once; see Pin in
/// chaining.cc). Error when `schedule` ends past the horizon or does not satisfy the
/// model (its precedences cannot be posted), or when `deadline` passes (checked between
/// its steps; `pos` may then hold some of the chains).
Status ChainSchedule(const Schedule& schedule, PartialOrderSchedule& pos, double horizon_margin = -1.0,
                     std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

}  // namespace roverloop::core
