/// The cost of incremental propagation in TemporalNetwork on job-shop-shaped
/// networks: jobs are chains of activities (one per machine, durations 1..99), and
/// the scheduler posts machine precedences end(x) <= start(y) one at a time, as a
/// precedence-constraint-posting solver does (ESTA, Cesta et al. 2002). The
/// precedences come from a feasible list schedule, so every post is accepted.
///
///   BM_PostMachinePrecedences/J/M  time and propagation work per Post
///   BM_RetractTenPercent/J/M       Retract of 10% of the posted precedences
///                                  (one call, which recomputes every bound)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "core/check.h"
#include "core/temporal_network.h"

namespace roverloop::core {
namespace {

// A uniform integer in [lo, hi]; std::uniform_int_distribution differs between
// standard libraries (STYLE.md, "Determinism").
int64_t DrawInt(std::mt19937_64& rng, int64_t lo, int64_t hi) {
  const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
  return lo + static_cast<int64_t>(rng() % span);
}

template <typename T>
void Shuffle(std::mt19937_64& rng, std::vector<T>& items) {
  for (size_t i = items.size(); i > 1; --i) {
    std::swap(items[i - 1], items[static_cast<size_t>(DrawInt(rng, 0, static_cast<int64_t>(i) - 1))]);
  }
}

// end(before) <= start(after), posted as t(end) - t(start) <= 0.
struct MachinePrecedence {
  PointId start_of_after;
  PointId end_of_before;
};

// A job shop with the job chains and durations already in the network, and the
// machine precedences still to post (in a random order).
struct JobShopNetwork {
  TemporalNetwork network{0};
  std::vector<MachinePrecedence> precedences;
};

JobShopNetwork MakeJobShopNetwork(int num_jobs, int num_machines, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int num_activities = num_jobs * num_machines;
  // Activity j * num_machines + k is the k-th of job j; it runs on machine[...].
  std::vector<Time> duration(static_cast<size_t>(num_activities));
  std::vector<int> machine(static_cast<size_t>(num_activities));
  Time horizon = 0;
  for (int j = 0; j < num_jobs; ++j) {
    std::vector<int> route(static_cast<size_t>(num_machines));
    for (int k = 0; k < num_machines; ++k) route[static_cast<size_t>(k)] = k;
    Shuffle(rng, route);
    for (int k = 0; k < num_machines; ++k) {
      const size_t a = static_cast<size_t>(j * num_machines + k);
      duration[a] = DrawInt(rng, 1, 99);
      machine[a] = route[static_cast<size_t>(k)];
      horizon += duration[a];
    }
  }

  JobShopNetwork shop;
  shop.network = TemporalNetwork(horizon);
  TemporalNetwork& net = shop.network;
  for (int a = 0; a < num_activities; ++a) {
    net.AddPoint();
    net.AddPoint();
    ROVERLOOP_CHECK(net.PostInterval(StartOf(a), EndOf(a), duration[static_cast<size_t>(a)],
                                     duration[static_cast<size_t>(a)]));
    if (a % num_machines != 0) ROVERLOOP_CHECK(net.Post(StartOf(a), EndOf(a - 1), 0) != kNoEdge);
  }

  // A list schedule in a random job order: each activity starts when its job and
  // its machine are free. Its machine sequences are consistent with the horizon
  // (every start is the end of an earlier activity, so makespan <= sum of durations).
  std::vector<int> next_of_job(static_cast<size_t>(num_jobs), 0);
  std::vector<Time> job_free(static_cast<size_t>(num_jobs), 0);
  std::vector<Time> machine_free(static_cast<size_t>(num_machines), 0);
  std::vector<int> last_on_machine(static_cast<size_t>(num_machines), -1);
  std::vector<int> pending;
  for (int j = 0; j < num_jobs; ++j) {
    for (int k = 0; k < num_machines; ++k) pending.push_back(j);
  }
  Shuffle(rng, pending);
  for (int j : pending) {
    const size_t job = static_cast<size_t>(j);
    const int a = j * num_machines + next_of_job[job]++;
    const size_t m = static_cast<size_t>(machine[static_cast<size_t>(a)]);
    const Time start = std::max(job_free[job], machine_free[m]);
    job_free[job] = machine_free[m] = start + duration[static_cast<size_t>(a)];
    if (last_on_machine[m] >= 0) shop.precedences.push_back({StartOf(a), EndOf(last_on_machine[m])});
    last_on_machine[m] = a;
  }
  Shuffle(rng, shop.precedences);
  return shop;
}

// Posts every precedence of `shop` into `net`; returns the edge ids.
std::vector<EdgeId> PostAll(const JobShopNetwork& shop, TemporalNetwork& net) {
  std::vector<EdgeId> edges;
  edges.reserve(shop.precedences.size());
  for (const MachinePrecedence& p : shop.precedences) {
    const EdgeId e = net.Post(p.start_of_after, p.end_of_before, 0);
    ROVERLOOP_CHECK(e != kNoEdge);
    edges.push_back(e);
  }
  return edges;
}

void BM_PostMachinePrecedences(benchmark::State& state) {
  const JobShopNetwork shop = MakeJobShopNetwork(static_cast<int>(state.range(0)),
                                                 static_cast<int>(state.range(1)), 2002);
  const double num_posts = static_cast<double>(shop.precedences.size());
  int64_t work = 0;
  for (auto _ : state) {
    state.PauseTiming();
    TemporalNetwork net = shop.network;
    const int64_t work_before = net.propagation_work();
    state.ResumeTiming();
    for (const MachinePrecedence& p : shop.precedences) {
      benchmark::DoNotOptimize(net.Post(p.start_of_after, p.end_of_before, 0));
    }
    work = net.propagation_work() - work_before;
  }
  state.counters["points"] = shop.network.num_points();
  state.counters["posts"] = num_posts;
  state.counters["time_per_post"] =
      benchmark::Counter(num_posts, benchmark::Counter::kIsIterationInvariantRate |
                                        benchmark::Counter::kInvert);
  state.counters["work_per_post"] = static_cast<double>(work) / num_posts;
}

void BM_RetractTenPercent(benchmark::State& state) {
  const JobShopNetwork shop = MakeJobShopNetwork(static_cast<int>(state.range(0)),
                                                 static_cast<int>(state.range(1)), 2002);
  TemporalNetwork net = shop.network;
  std::vector<EdgeId> posted = PostAll(shop, net);
  std::mt19937_64 rng(7);
  Shuffle(rng, posted);
  posted.resize(posted.size() / 10);
  std::vector<MachinePrecedence> retracted;
  for (EdgeId e : posted) retracted.push_back({net.edge(e).from, net.edge(e).to});
  int64_t work = 0;
  for (auto _ : state) {
    const int64_t work_before = net.propagation_work();
    net.Retract(posted);
    work = net.propagation_work() - work_before;
    // Put them back (untimed) so every iteration retracts from the full network.
    state.PauseTiming();
    for (size_t i = 0; i < retracted.size(); ++i) {
      posted[i] = net.Post(retracted[i].start_of_after, retracted[i].end_of_before, 0);
    }
    state.ResumeTiming();
  }
  state.counters["points"] = net.num_points();
  state.counters["edges"] = net.num_edges();
  state.counters["retracted"] = static_cast<double>(posted.size());
  state.counters["work_per_retract"] = static_cast<double>(work);
}

void JobShopSizes(benchmark::internal::Benchmark* b) {
  b->Args({15, 15})->Args({30, 10})->Args({20, 20})->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_PostMachinePrecedences)->Apply(JobShopSizes);
BENCHMARK(BM_RetractTenPercent)->Apply(JobShopSizes);

}  // namespace
}  // namespace roverloop::core

BENCHMARK_MAIN();
