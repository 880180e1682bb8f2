#include "coordinator/event_campaign.h"

#include <algorithm>
#include <cmath>

#include "core/random.h"

namespace roverloop::coordinator {
namespace {

// Exponential inter-arrival times of a Poisson process of `rate` per time unit, drawn
// through our own helper (std:: distributions differ between libraries).
std::vector<core::Time> Arrivals(core::Prng& prng, double rate, core::Time horizon) {
  std::vector<core::Time> times;
  if (rate <= 0.0) return times;
  double t = 0.0;
  while (true) {
    t += -std::log(1.0 - prng.Uniform01()) / rate;
    if (t >= static_cast<double>(horizon) || times.size() >= 10000) break;
    times.push_back(static_cast<core::Time>(t));
  }
  return times;
}

proto::ActivityRef DrawActivity(core::Prng& prng, const proto::Scenario& scenario) {
  const proto::Job& job = scenario.jobs(static_cast<int>(prng.UniformInt(0, scenario.jobs_size() - 1)));
  const int n = job.operations_size();
  proto::ActivityRef ref;
  ref.set_job(job.name());
  // 2n + 2 arm activities and n processes: draw one of them evenly.
  const int64_t k = prng.UniformInt(0, 3 * n + 1);
  if (k <= n) {
    ref.set_kind(proto::ActivityRef::LOAD);
    ref.set_index(static_cast<int32_t>(k));
  } else if (k <= 2 * n + 1) {
    ref.set_kind(proto::ActivityRef::UNLOAD);
    ref.set_index(static_cast<int32_t>(k - n));
  } else {
    ref.set_kind(proto::ActivityRef::PROCESS);
    ref.set_index(static_cast<int32_t>(k - 2 * n - 1));
  }
  return ref;
}

int64_t Magnitude(core::Prng& prng, int64_t max) { return max <= 1 ? 1 : prng.UniformInt(1, max); }

}  // namespace

std::vector<proto::Event> DrawCampaign(const proto::Scenario& scenario,
                                       const proto::RandomCampaign& campaign, uint64_t seed,
                                       core::Time horizon) {
  core::Prng prng(core::Prng::SeedFor(seed + campaign.seed_offset(), "coordinator/campaign"));
  std::vector<proto::Event> events;
  if (scenario.jobs_size() > 0) {
    for (core::Time t : Arrivals(prng, campaign.activity_delay_rate(), horizon)) {
      proto::Event& e = events.emplace_back();
      e.set_time(t);
      *e.mutable_activity_delay()->mutable_activity() = DrawActivity(prng, scenario);
      e.mutable_activity_delay()->set_amount(Magnitude(prng, campaign.max_delay()));
    }
    for (core::Time t : Arrivals(prng, campaign.duration_change_rate(), horizon)) {
      proto::Event& e = events.emplace_back();
      e.set_time(t);
      *e.mutable_duration_change()->mutable_activity() = DrawActivity(prng, scenario);
      e.mutable_duration_change()->set_extra(Magnitude(prng, campaign.max_extra()));
    }
  }
  if (scenario.facilities_size() > 0) {
    for (core::Time t : Arrivals(prng, campaign.facility_breakdown_rate(), horizon)) {
      proto::Event& e = events.emplace_back();
      e.set_time(t);
      auto* b = e.mutable_facility_breakdown();
      b->set_facility(scenario.facilities(static_cast<int>(prng.UniformInt(0, scenario.facilities_size() - 1))).name());
      b->set_from(t);
      b->set_to(t + Magnitude(prng, campaign.max_outage()));
    }
  }
  if (scenario.rovers_size() > 0) {
    for (core::Time t : Arrivals(prng, campaign.capacity_loss_rate(), horizon)) {
      proto::Event& e = events.emplace_back();
      e.set_time(t);
      const proto::Rover& rover = scenario.rovers(static_cast<int>(prng.UniformInt(0, scenario.rovers_size() - 1)));
      auto* c = e.mutable_capacity_loss();
      c->set_rover(rover.name());
      c->set_amount(static_cast<int32_t>(Magnitude(prng, rover.capacity())));
      c->set_from(t);
      c->set_to(t + Magnitude(prng, campaign.max_outage()));
    }
    for (core::Time t : Arrivals(prng, campaign.energy_loss_rate(), horizon)) {
      proto::Event& e = events.emplace_back();
      e.set_time(t);
      e.mutable_energy_loss()->set_rover(
          scenario.rovers(static_cast<int>(prng.UniformInt(0, scenario.rovers_size() - 1))).name());
      e.mutable_energy_loss()->set_amount(Magnitude(prng, campaign.max_energy_loss()));
    }
    // Drawn last, so that adding the kind left the other kinds' draws as they were; at
    // least one rover is never disabled.
    std::vector<int> working(static_cast<size_t>(scenario.rovers_size()));
    for (size_t r = 0; r < working.size(); ++r) working[r] = static_cast<int>(r);
    for (core::Time t : Arrivals(prng, campaign.rover_disabled_rate(), horizon)) {
      if (working.size() <= 1) break;
      const size_t k = static_cast<size_t>(prng.UniformInt(0, static_cast<int64_t>(working.size()) - 1));
      proto::Event& e = events.emplace_back();
      e.set_time(t);
      e.mutable_rover_disabled()->set_rover(scenario.rovers(working[k]).name());
      working.erase(working.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const proto::Event& a, const proto::Event& b) { return a.time() < b.time(); });
  return events;
}

}  // namespace roverloop::coordinator
