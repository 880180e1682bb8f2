/// Bid latency of the goal auction (DESIGN.md, "Many rovers", "Goals"): one agent's
/// session (agents/agent_session.h) answers a BidRequest for one job while its auction
/// plan holds 40 jobs already awarded (a generated laboratory scenario, one rover, 41
/// jobs, 4 facilities, loose battery, seed 1). Each iteration is one BidRequest ->
/// BidReply through AgentSession::Handle: the job's insertion by extended ESTA, as the
/// agent computes it over the link. Counters: p50_ms and p99_ms of the iterations'
/// wall times (computed here from every iteration), and the bid's makespan.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "agents/agent_session.h"
#include "proto/scenario_generator.h"

namespace roverloop {
namespace {

constexpr int kPlanned = 40;

void BM_BidOnFortyJobPlan(benchmark::State& state) {
  proto::GeneratorOptions generator;
  generator.rovers = 1;
  generator.jobs = kPlanned + 1;
  generator.facilities = 4;
  generator.battery = proto::BatteryRegime::kLoose;
  generator.seed = 1;
  proto::Welcome welcome;
  *welcome.mutable_scenario() = proto::MakeGeneratedScenario(generator);
  welcome.set_rover(welcome.scenario().rovers(0).name());
  welcome.set_rover_index(0);
  welcome.mutable_setup()->set_seed(1);
  core::StatusOr<std::unique_ptr<agents::AgentSession>> session = agents::AgentSession::Create(welcome);
  if (!session.ok()) {
    state.SkipWithError(session.status().message().c_str());
    return;
  }
  // The plan: the first 40 jobs awarded in order.
  for (int j = 0; j < kPlanned; ++j) {
    proto::Envelope award;
    award.mutable_award()->set_job(welcome.scenario().jobs(j).name());
    const proto::Envelope answer = (*session)->Handle(award);
    if (!answer.award_reply().committed().ok()) {
      state.SkipWithError(answer.award_reply().committed().error().c_str());
      return;
    }
  }
  proto::Envelope request;
  request.mutable_bid_request()->add_jobs(welcome.scenario().jobs(kPlanned).name());
  std::vector<double> ms;
  int64_t makespan = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const proto::Envelope reply = (*session)->Handle(request);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (reply.bid_reply().bids_size() != 1 || !reply.bid_reply().bids(0).ok()) {
      state.SkipWithError("the bid was refused");
      return;
    }
    makespan = reply.bid_reply().bids(0).makespan();
  }
  std::sort(ms.begin(), ms.end());
  auto quantile = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<size_t>(q * static_cast<double>(ms.size())))]; };
  state.counters["p50_ms"] = quantile(0.50);
  state.counters["p99_ms"] = quantile(0.99);
  state.counters["bid_makespan"] = static_cast<double>(makespan);
}
BENCHMARK(BM_BidOnFortyJobPlan)->Iterations(30)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roverloop

BENCHMARK_MAIN();
