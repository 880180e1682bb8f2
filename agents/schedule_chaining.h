#pragma once
/// A partial order behind a fixed-time schedule, by chaining (Policella, Cesta, Oddi &
/// Smith 2004): core::Solve returns start times, not the precedences it posted, so the
/// agent recovers a set of precedences that the schedule satisfies and that resolves
/// every unary and cumulative resource, for the local repair strategy to keep.

#include <vector>

#include "core/model.h"
#include "core/partial_order_schedule.h"

namespace roverloop::agents {

/// Precedences satisfied by `schedule` that order every resource of `model`:
///  - each unary resource: its activities in order of start (then end, then id), each
///    consecutive pair x, y as end(x) + setup(x, y) <= start(y);
///  - each cumulative resource of capacity C: its uses in order of start are placed on
///    C chains, a use of `amount` units on that many chains whose last use ended by its
///    start (the latest-ending first), and after the last use of each (to -> from).
/// Reservoirs get none: ESTA levels them again from the re-posted orderings.
/// Precondition: `schedule` has one start per activity of `model`.
std::vector<core::Precedence> MakeChainPrecedences(const core::Model& model,
                                                   const core::Schedule& schedule);

}  // namespace roverloop::agents
