#pragma once
/// Random fault campaigns: exogenous events drawn from a RandomCampaign's rates, one
/// Poisson process per kind over the mission, with seeded magnitudes and targets.

#include <cstdint>
#include <vector>

#include "core/model.h"
#include "proto/scenario.pb.h"

namespace roverloop::coordinator {

/// The events of `campaign` over [0, horizon) for `scenario`, in time order. The
/// stream is Prng(SeedFor(seed + campaign.seed_offset, "coordinator/campaign")): the same arguments give
/// the same events. Targets: a uniformly drawn job activity (delay, duration change),
/// facility (breakdown) or rover (capacity, energy loss).
std::vector<proto::Event> DrawCampaign(const proto::Scenario& scenario,
                                       const proto::RandomCampaign& campaign, uint64_t seed,
                                       core::Time horizon);

}  // namespace roverloop::coordinator
