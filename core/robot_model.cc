#include "core/robot_model.h"

#include <algorithm>
#include <limits>
#include <optional>

namespace roverloop::core {

const char* RobotActivityKindName(RobotActivityKind kind) {
  switch (kind) {
    case RobotActivityKind::kLoad:
      return "load";
    case RobotActivityKind::kUnload:
      return "unload";
    case RobotActivityKind::kProcess:
      return "process";
  }
  return "?";
}

StatusOr<RobotModel> CompileRobotProblem(const RobotProblem& problem,
                                         const std::vector<int>& job_rover) {
  if (problem.rovers.empty()) return Status::Error("the problem has no rover: add one");
  if (!job_rover.empty() && job_rover.size() != problem.jobs.size()) {
    return Status::Error("job_rover has " + std::to_string(job_rover.size()) +
                         " entries for " + std::to_string(problem.jobs.size()) + " jobs");
  }
  const int num_rovers = static_cast<int>(problem.rovers.size());
  auto rover_of = [&](size_t j) { return job_rover.empty() ? 0 : job_rover[j]; };
  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    if (rover_of(j) < 0 || rover_of(j) >= num_rovers) {
      return Status::Error("job '" + problem.jobs[j].name + "' is assigned to rover " +
                           std::to_string(rover_of(j)) + ", which does not exist");
    }
  }

  for (const RobotJob& job : problem.jobs) {
    if (job.first_operation < 0 || job.release < 0) {
      return Status::Error("job '" + job.name + "': first_operation = " + std::to_string(job.first_operation) +
                           ", release = " + std::to_string(job.release) + ": both must be >= 0");
    }
  }

  RobotModel out;
  Model& model = out.model;
  model.name = problem.name;
  const size_t num_sites = problem.sites.size();
  // Every list sized before it is filled: growing them one push at a time copied a
  // 100,000-job model's millions of activities and constraints about 20 times over.
  size_t arm_total = 0;
  size_t process_total = 0;
  std::vector<size_t> arm_count(static_cast<size_t>(num_rovers), 0);
  std::vector<size_t> leg_count(static_cast<size_t>(num_rovers), 0);
  std::vector<size_t> facility_count(problem.facilities.size(), 0);
  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    const RobotJob& job = problem.jobs[j];
    const size_t arm_activities = 2 * job.operations.size() + (job.on_board ? 1 : 2);
    arm_total += arm_activities;
    process_total += job.operations.size();
    arm_count[static_cast<size_t>(rover_of(j))] += arm_activities;
    leg_count[static_cast<size_t>(rover_of(j))] += job.operations.size() + 1;
    for (const RobotOperation& op : job.operations) {
      if (op.facility >= 0 && static_cast<size_t>(op.facility) < facility_count.size()) {
        ++facility_count[static_cast<size_t>(op.facility)];
      }
    }
  }
  model.activities.reserve(arm_total + process_total);
  // Per job: three per operation (the trip to its unload, the process between unload
  // and load), the trip to the destination and a release.
  model.constraints.reserve(2 * problem.jobs.size() + 3 * process_total);
  out.activities.reserve(arm_total + process_total);
  out.job_activities.reserve(problem.jobs.size());
  for (size_t f = 0; f < problem.facilities.size(); ++f) {
    model.unary_resources.push_back({"facility " + problem.facilities[f].name, {}, {}, {}, {}});
    model.unary_resources.back().activities.reserve(facility_count[f]);
  }
  for (int r = 0; r < num_rovers; ++r) {
    const RoverSpec& rover = problem.rovers[static_cast<size_t>(r)];
    out.arm.push_back(static_cast<int>(model.unary_resources.size()));
    UnaryResource arm;
    arm.name = "arm " + rover.name;
    arm.setup_matrix = problem.travel[static_cast<size_t>(r)];
    arm.initial_setup = problem.travel[static_cast<size_t>(r)][static_cast<size_t>(rover.depot)];
    arm.activities.reserve(arm_count[static_cast<size_t>(r)]);
    arm.setup_class.reserve(arm_count[static_cast<size_t>(r)]);
    model.unary_resources.push_back(std::move(arm));
    out.capacity.push_back(static_cast<int>(model.cumulative_resources.size()));
    model.cumulative_resources.push_back({"capacity " + rover.name, rover.capacity, {}});
    model.cumulative_resources.back().uses.reserve(leg_count[static_cast<size_t>(r)]);
    out.battery.push_back(static_cast<int>(model.reservoirs.size()));
    Reservoir battery;
    battery.name = "battery " + rover.name;
    battery.initial = rover.initial_level;
    battery.floor = rover.floor();
    battery.ceiling = rover.battery_capacity;
    battery.production_per_unit = rover.charge_rate;
    battery.transition_resource = out.arm.back();
    battery.transition_energy = problem.transport_energy[static_cast<size_t>(r)];
    battery.initial_transition =
        problem.transport_energy[static_cast<size_t>(r)][static_cast<size_t>(rover.depot)];
    battery.consumptions.reserve(arm_count[static_cast<size_t>(r)]);
    model.reservoirs.push_back(std::move(battery));
  }

  Time work = 0;
  Time longest_trip = 0;
  int64_t energy = 0;
  int64_t largest_trip_energy = 0;
  for (int r = 0; r < num_rovers; ++r) {
    for (size_t a = 0; a < num_sites; ++a) {
      for (size_t b = 0; b < num_sites; ++b) {
        longest_trip = std::max(longest_trip, problem.travel[static_cast<size_t>(r)][a][b]);
        largest_trip_energy =
            std::max(largest_trip_energy, problem.transport_energy[static_cast<size_t>(r)][a][b]);
      }
    }
  }
  int64_t slowest_charge = 0;
  for (const RoverSpec& rover : problem.rovers) {
    slowest_charge = slowest_charge == 0 ? rover.charge_rate : std::min(slowest_charge, rover.charge_rate);
  }

  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    const RobotJob& job = problem.jobs[j];
    const int r = rover_of(j);
    const RoverSpec& rover = problem.rovers[static_cast<size_t>(r)];
    UnaryResource& arm = model.unary_resources[static_cast<size_t>(out.arm[static_cast<size_t>(r)])];
    CumulativeResource& capacity =
        model.cumulative_resources[static_cast<size_t>(out.capacity[static_cast<size_t>(r)])];
    Reservoir& battery = model.reservoirs[static_cast<size_t>(out.battery[static_cast<size_t>(r)])];
    auto& chain = out.job_activities.emplace_back();

    // Operation indices count from the whole chain: a job taken up part-way starts at
    // `first_operation` (RobotJob).
    const int first = job.first_operation;
    const int last = first + static_cast<int>(job.operations.size());
    auto add_arm = [&](RobotActivityKind kind, int operation, int site, int facility) {
      const bool load = kind == RobotActivityKind::kLoad;
      const std::string name =
          job.name + (load ? ".L" : ".U") +
          (operation < 0 ? "0" : operation >= last ? "end" : std::to_string(operation + 1));
      const ActivityId a = model.AddActivity(name, load ? rover.load_duration : rover.unload_duration);
      out.activities.push_back({kind, static_cast<int>(j), operation, site, facility, r});
      arm.activities.push_back(a);
      arm.setup_class.push_back(site);
      battery.consumptions.push_back(
          {StartOf(a), load ? rover.energy_per_load : rover.energy_per_unload, name});
      chain.push_back(a);
      work += model.activities[a].duration;
      energy += load ? rover.energy_per_load : rover.energy_per_unload;
      return a;
    };
    const auto& travel = problem.travel[static_cast<size_t>(r)];
    // The leg that carries the item to each unload starts at its load (at time 0 for an
    // item already on board).
    std::optional<ActivityId> last_load;
    if (!job.on_board) {
      last_load = add_arm(RobotActivityKind::kLoad, first - 1, job.origin, -1);
      if (job.release > 0) model.AddPrecedence(kOrigin, StartOf(*last_load), job.release);
    }
    auto leg_from = [&]() { return last_load ? StartOf(*last_load) : kOrigin; };
    int last_site = job.origin;
    for (size_t i = 0; i < job.operations.size(); ++i) {
      const RobotOperation& op = job.operations[i];
      const int site = problem.facilities[static_cast<size_t>(op.facility)].site;
      const int operation = first + static_cast<int>(i);
      const ActivityId unload = add_arm(RobotActivityKind::kUnload, operation, site, op.facility);
      if (last_load) {
        model.AddPrecedence(EndOf(*last_load), StartOf(unload),
                            travel[static_cast<size_t>(last_site)][static_cast<size_t>(site)]);
      }
      capacity.uses.push_back({leg_from(), EndOf(unload), 1, job.name + " leg " + std::to_string(operation)});
      const ActivityId process = model.AddActivity(job.name + ".P" + std::to_string(operation + 1), op.processing);
      out.activities.push_back({RobotActivityKind::kProcess, static_cast<int>(j), operation, site, op.facility, -1});
      model.unary_resources[static_cast<size_t>(op.facility)].activities.push_back(process);
      chain.push_back(process);
      work += op.processing;
      model.AddPrecedence(EndOf(unload), StartOf(process));
      last_load = add_arm(RobotActivityKind::kLoad, operation, site, op.facility);
      model.AddPrecedence(EndOf(process), StartOf(*last_load));
      last_site = site;
    }
    const ActivityId drop = add_arm(RobotActivityKind::kUnload, last, job.destination, -1);
    if (last_load) {
      model.AddPrecedence(EndOf(*last_load), StartOf(drop),
                          travel[static_cast<size_t>(last_site)][static_cast<size_t>(job.destination)]);
    }
    capacity.uses.push_back({leg_from(), EndOf(drop), 1, job.name + " leg " + std::to_string(last)});
  }
  // A release only delays what follows it.
  Time latest_release = 0;
  for (const RobotJob& job : problem.jobs) latest_release = std::max(latest_release, job.release);
  // Enough time for any serial schedule: all work, a longest trip before every arm
  // activity, and a wait to recharge everything that is consumed from empty.
  const Time arm_activities = static_cast<Time>(out.activities.size());
  const int64_t all_energy = energy + (arm_activities + 1) * largest_trip_energy;
  const Time recharge = slowest_charge > 0 ? (all_energy + slowest_charge - 1) / slowest_charge : 0;
  model.horizon = std::max<Time>(1, latest_release + work + (arm_activities + 1) * longest_trip + recharge);
  return out;
}

namespace {

using Matrix = std::vector<std::vector<int64_t>>;

// All-pairs shortest paths (Floyd-Warshall): a walk's cost along `m` is never below
// the cost along the closure, and the closure satisfies the triangle inequality.
Matrix CalcShortestPaths(Matrix m) {
  const size_t n = m.size();
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) m[i][j] = std::min(m[i][j], m[i][k] + m[k][j]);
    }
  }
  return m;
}

// A lower bound on the cost, under `closure` (triangle inequality), of any walk that
// starts at `start` and visits every site of `sites`. Two bounds, the larger kept:
//  - shortcutting the walk to first visits gives a Hamiltonian path over
//    {start} + sites that costs no more (triangle inequality); that path is a spanning
//    tree, so it costs at least a minimum spanning tree under the symmetric weights
//    min(c(x, y), c(y, x));
//  - every site other than `start` is entered at least once, each time by a distinct
//    step from another node, so the walk costs at least the sum over those sites of
//    their cheapest entry from another node of {start} + sites.
// (A nearest-neighbour tour is an upper bound, not a lower one, so it is not used.)
int64_t CalcLeastWalk(const Matrix& closure, int start, std::vector<int> sites) {
  sites.push_back(start);
  std::sort(sites.begin(), sites.end());
  sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
  const size_t n = sites.size();
  if (n <= 1) return 0;
  auto cost = [&](size_t a, size_t b) {
    return closure[static_cast<size_t>(sites[a])][static_cast<size_t>(sites[b])];
  };
  constexpr int64_t kInfinity = std::numeric_limits<int64_t>::max();
  // Prim's algorithm, O(n^2).
  std::vector<int64_t> link(n, kInfinity);
  std::vector<bool> in_tree(n, false);
  link[0] = 0;
  int64_t tree = 0;
  for (size_t step = 0; step < n; ++step) {
    size_t next = n;
    for (size_t v = 0; v < n; ++v) {
      if (!in_tree[v] && (next == n || link[v] < link[next])) next = v;
    }
    in_tree[next] = true;
    tree += link[next];
    for (size_t v = 0; v < n; ++v) {
      if (!in_tree[v]) link[v] = std::min(link[v], std::min(cost(next, v), cost(v, next)));
    }
  }
  int64_t entries = 0;
  for (size_t v = 0; v < n; ++v) {
    if (sites[v] == start) continue;
    int64_t cheapest = kInfinity;
    for (size_t u = 0; u < n; ++u) {
      if (u != v) cheapest = std::min(cheapest, cost(u, v));
    }
    entries += cheapest;
  }
  return std::max(tree, entries);
}

// One carried leg: loaded at site `from`, unloaded at site `to`.
struct Leg {
  int from = 0;
  int to = 0;
};

// With capacity 1, a lower bound on the cost, under `closure`, of the arm's walk, over
// `legs` whose holds [start(L), end(U)) cannot be empty: between such a leg's load and
// its unload the arm does no load or unload of another such leg (it would hold a second
// unit of capacity), so the walk splits into depot -> L1, L1 -> U1, U1 -> L2, ...: each
// leg's trip from -> to is driven loaded, and each leg's load is entered from `start`
// (the first) or from the unload site of another leg. Activities of legs left out
// (empty holds) only make detours, which the triangle inequality of `closure` covers.
int64_t CalcCapacityOneWalk(const Matrix& closure, int start, const std::vector<Leg>& legs) {
  int64_t cost = 0;
  for (size_t l = 0; l < legs.size(); ++l) {
    const size_t from = static_cast<size_t>(legs[l].from);
    cost += closure[from][static_cast<size_t>(legs[l].to)];
    int64_t entry = closure[static_cast<size_t>(start)][from];
    for (size_t k = 0; k < legs.size(); ++k) {
      if (k != l) entry = std::min(entry, closure[static_cast<size_t>(legs[k].to)][from]);
    }
    cost += entry;
  }
  return cost;
}

// The least cost of a min-cost transportation problem: `supply[u]` units leave source
// u, `demand[v]` arrive at sink v, a unit from u to v costs `cost[u][v]` (kNoRoute: no
// arc); arcs are uncapacitated. Successive shortest paths (Bellman-Ford on the residual
// graph, which holds negative arcs), each path carrying as much as it can. Returns -1
// when the demand cannot be met. Sizes are the sites of one rover's walk, so dense.
constexpr int64_t kNoRoute = std::numeric_limits<int64_t>::max();

int64_t CalcTransportationCost(const std::vector<int64_t>& supply, const std::vector<int64_t>& demand,
                               const Matrix& cost) {
  const size_t ns = supply.size(), nd = demand.size();
  // Nodes: 0 the super source, 1..ns the sources, ns+1..ns+nd the sinks, ns+nd+1 the super sink.
  const size_t n = ns + nd + 2, source = 0, sink = n - 1;
  struct Arc {
    size_t to;
    int64_t capacity;
    int64_t cost;
  };
  std::vector<Arc> arcs;
  std::vector<std::vector<size_t>> out(n);
  auto add = [&](size_t from, size_t to, int64_t capacity, int64_t c) {
    out[from].push_back(arcs.size());
    arcs.push_back({to, capacity, c});
    out[to].push_back(arcs.size());
    arcs.push_back({from, 0, -c});
  };
  int64_t wanted = 0;
  for (size_t u = 0; u < ns; ++u) {
    if (supply[u] > 0) add(source, 1 + u, supply[u], 0);
  }
  for (size_t v = 0; v < nd; ++v) {
    if (demand[v] > 0) add(1 + ns + v, sink, demand[v], 0);
    wanted += demand[v];
  }
  for (size_t u = 0; u < ns; ++u) {
    for (size_t v = 0; v < nd; ++v) {
      if (cost[u][v] != kNoRoute) add(1 + u, 1 + ns + v, wanted, cost[u][v]);
    }
  }
  int64_t total = 0;
  while (wanted > 0) {
    std::vector<int64_t> distance(n, kNoRoute);
    std::vector<size_t> via(n, arcs.size());
    distance[source] = 0;
    for (size_t round = 0; round < n; ++round) {
      bool changed = false;
      for (size_t x = 0; x < n; ++x) {
        if (distance[x] == kNoRoute) continue;
        for (size_t a : out[x]) {
          if (arcs[a].capacity > 0 && distance[x] + arcs[a].cost < distance[arcs[a].to]) {
            distance[arcs[a].to] = distance[x] + arcs[a].cost;
            via[arcs[a].to] = a;
            changed = true;
          }
        }
      }
      if (!changed) break;
    }
    if (distance[sink] == kNoRoute) return -1;
    int64_t flow = wanted;
    for (size_t x = sink; x != source; x = arcs[via[x] ^ 1].to) flow = std::min(flow, arcs[via[x]].capacity);
    for (size_t x = sink; x != source; x = arcs[via[x] ^ 1].to) {
      arcs[via[x]].capacity -= flow;
      arcs[via[x] ^ 1].capacity += flow;
    }
    total += flow * distance[sink];
    wanted -= flow;
  }
  return total;
}

// A lower bound on the cost, under `closure`, of the arm's walk from `start` when it
// carries at most `capacity` items. The walk is a sequence of visits, a visit being a
// run of consecutive arm activities at one site. An item loaded in a visit is still on
// board when the visit ends (its unload is at another site), and one unloaded was on
// board when it began, except on a leg that starts and ends at that site: so a visit
// makes at most `capacity` loads and at most `capacity` unloads of the other legs, and
// a site needs at least ceil(max(loads, unloads) / capacity) visits, and at least
// `least_visits` (one per return of a job to it; the start counts as a visit of `start`). Every visit but the start is
// entered from the visit before it, at another site, and every visit but the last is
// left: with trips x[u][v], each site is entered at least as often as it needs and
// left at most as often as it is entered (the start once more). The least cost of
// such trips, a transportation problem from exits to entries (a unit from u back to u
// goes through another site; one unit, the last, may stop anywhere), bounds the walk;
// it is at least the sum over sites of their entries times their cheapest entry.
// Counting held items needs legs of positive length: the caller asks for it only with
// load or unload time.
int64_t CalcVisitWalk(const Matrix& closure, int start, const std::vector<int>& sites,
                      const std::vector<Leg>& legs, const std::vector<int64_t>& least_visits, int64_t capacity) {
  if (capacity <= 0 || sites.empty()) return 0;
  const size_t n = closure.size();
  std::vector<int64_t> loads(n, 0), unloads(n, 0);
  std::vector<uint8_t> present(n, 0);
  present[static_cast<size_t>(start)] = 1;
  for (int site : sites) present[static_cast<size_t>(site)] = 1;
  for (const Leg& leg : legs) {
    if (leg.from == leg.to) continue;
    ++unloads[static_cast<size_t>(leg.to)];
    ++loads[static_cast<size_t>(leg.from)];
  }
  std::vector<size_t> nodes;
  for (size_t v = 0; v < n; ++v) {
    if (present[v]) nodes.push_back(v);
  }
  if (nodes.size() <= 1) return 0;
  // Entries each site needs; the start's first visit needs none.
  const size_t m = nodes.size();
  std::vector<int64_t> supply(m), demand(m + 1, 0);
  for (size_t k = 0; k < m; ++k) {
    const size_t v = nodes[k];
    const int64_t visits =
        std::max({least_visits[v], (unloads[v] + capacity - 1) / capacity, (loads[v] + capacity - 1) / capacity});
    const bool is_start = static_cast<int>(v) == start;
    demand[k] = std::max<int64_t>(0, visits - (is_start ? 1 : 0));
    supply[k] = demand[k] + (is_start ? 1 : 0);
  }
  demand[m] = 1;  // the last visit is left by no trip
  Matrix cost(m, std::vector<int64_t>(m + 1, 0));
  for (size_t a = 0; a < m; ++a) {
    for (size_t b = 0; b < m; ++b) {
      if (a != b) {
        cost[a][b] = closure[nodes[a]][nodes[b]];
        continue;
      }
      cost[a][a] = kNoRoute;
      for (size_t w = 0; w < m; ++w) {
        if (w != a) cost[a][a] = std::min(cost[a][a], closure[nodes[a]][nodes[w]] + closure[nodes[w]][nodes[a]]);
      }
    }
  }
  return std::max<int64_t>(0, CalcTransportationCost(supply, demand, cost));
}

// A lower bound on the cost, under `closure`, of the arm's walk when it carries at most
// `capacity` items: each leg's item is on board over the trips from its load to its
// unload, which cost at least closure(from, to) together, and no trip carries more than
// `capacity` items, so the walk costs at least the sum over legs of closure(from, to),
// divided by the capacity. Each trip
// lies inside the holds of the items it carries only if it takes time or the arm
// activities at its ends do: the caller asks for it only then.
int64_t CalcLoadedWalk(const Matrix& closure, const std::vector<Leg>& legs, int64_t capacity) {
  if (capacity <= 0) return 0;
  int64_t carried = 0;
  for (const Leg& leg : legs) carried += closure[static_cast<size_t>(leg.from)][static_cast<size_t>(leg.to)];
  return (carried + capacity - 1) / capacity;
}

}  // namespace

Time CalcRobotLowerBound(const RobotProblem& problem, const RobotModel& robot) {
  const Model& model = robot.model;
  const size_t num_rovers = problem.rovers.size();
  std::vector<Matrix> travel(num_rovers), energy(num_rovers);
  for (size_t r = 0; r < num_rovers; ++r) {
    travel[r] = CalcShortestPaths(problem.travel[r]);
    energy[r] = CalcShortestPaths(problem.transport_energy[r]);
  }
  // Per rover: arm work, arm sites, fixed energy; per facility: work, least head, least tail.
  std::vector<Time> arm_work(num_rovers, 0);
  std::vector<std::vector<int>> arm_sites(num_rovers);
  std::vector<std::vector<Leg>> legs(num_rovers);
  // Per rover and site, the most returns of one job to the site: consecutive arm
  // activities of a job at one site may share a visit, the others may not.
  std::vector<std::vector<int64_t>> least_visits(num_rovers, std::vector<int64_t>(problem.sites.size(), 0));
  std::vector<int64_t> fixed_energy(num_rovers, 0);
  std::vector<bool> has_jobs(num_rovers, false);
  constexpr Time kInfinity = std::numeric_limits<Time>::max();
  const size_t num_facilities = problem.facilities.size();
  std::vector<Time> facility_work(num_facilities, 0);
  std::vector<Time> least_head(num_facilities, kInfinity), least_tail(num_facilities, kInfinity);

  Time bound = 0;
  for (size_t j = 0; j < robot.job_activities.size(); ++j) {
    const std::vector<ActivityId>& chain = robot.job_activities[j];
    const size_t r = static_cast<size_t>(robot.activities[static_cast<size_t>(chain.front())].rover);
    const RoverSpec& rover = problem.rovers[r];
    has_jobs[r] = true;
    // The chain's time before each activity (its head) and its total length; trips
    // are taken between consecutive arm activities of the chain.
    std::vector<Time> head(chain.size());
    Time t = travel[r][static_cast<size_t>(rover.depot)]
                   [static_cast<size_t>(robot.activities[static_cast<size_t>(chain.front())].site)];
    int last_site = -1;
    std::vector<int64_t> returns(problem.sites.size(), 0);
    for (size_t k = 0; k < chain.size(); ++k) {
      const RobotActivity& info = robot.activities[static_cast<size_t>(chain[k])];
      if (info.kind != RobotActivityKind::kProcess) {
        if (info.site != last_site) {
          int64_t& visits = least_visits[r][static_cast<size_t>(info.site)];
          visits = std::max(visits, ++returns[static_cast<size_t>(info.site)]);
        }
        if (last_site >= 0) t += travel[r][static_cast<size_t>(last_site)][static_cast<size_t>(info.site)];
        // An item already on board is held from time 0, at the depot.
        if (info.kind == RobotActivityKind::kUnload) legs[r].push_back({last_site >= 0 ? last_site : rover.depot, info.site});
        last_site = info.site;
        arm_work[r] += model.activities[static_cast<size_t>(chain[k])].duration;
        arm_sites[r].push_back(info.site);
        fixed_energy[r] += info.kind == RobotActivityKind::kLoad ? rover.energy_per_load : rover.energy_per_unload;
      }
      head[k] = t;
      t += model.activities[static_cast<size_t>(chain[k])].duration;
    }
    bound = std::max(bound, t);  // (a)
    for (size_t k = 0; k < chain.size(); ++k) {
      const RobotActivity& info = robot.activities[static_cast<size_t>(chain[k])];
      if (info.kind != RobotActivityKind::kProcess) continue;
      const size_t f = static_cast<size_t>(info.facility);
      const Time duration = model.activities[static_cast<size_t>(chain[k])].duration;
      facility_work[f] += duration;
      least_head[f] = std::min(least_head[f], head[k]);
      least_tail[f] = std::min(least_tail[f], t - head[k] - duration);
    }
  }
  for (size_t f = 0; f < num_facilities; ++f) {
    if (facility_work[f] > 0 || least_head[f] != kInfinity) {
      bound = std::max(bound, least_head[f] + facility_work[f] + least_tail[f]);  // (c)
    }
  }
  for (size_t r = 0; r < num_rovers; ++r) {
    if (!has_jobs[r]) continue;
    const RoverSpec& rover = problem.rovers[r];
    // The capacity-1 walk needs legs that hold capacity for a positive time, in an
    // unambiguous order: with a load or unload duration every hold lasts; without, a
    // leg lasts when its trip does, and ties at one instant are harmless only when every
    // trip between distinct sites takes time.
    const bool timed = rover.load_duration > 0 || rover.unload_duration > 0;
    bool distinct_sites_apart = true;
    for (size_t a = 0; a < travel[r].size(); ++a) {
      for (size_t b = 0; b < travel[r].size(); ++b) distinct_sites_apart = distinct_sites_apart && (a == b || travel[r][a][b] > 0);
    }
    std::vector<Leg> lasting;
    for (const Leg& leg : legs[r]) {
      if (timed || travel[r][static_cast<size_t>(leg.from)][static_cast<size_t>(leg.to)] > 0) lasting.push_back(leg);
    }
    const bool capacity_one = rover.capacity == 1 && (timed || distinct_sites_apart);
    // The loaded walk counts the items over each trip: on a trip that takes time they
    // are all held; on one that takes none (energy spent between sites at one place),
    // only when the arm activities at both its ends last.
    const bool instants_held = rover.load_duration > 0 && rover.unload_duration > 0;
    auto least_walk = [&](const Matrix& closure, bool loaded) {
      const int64_t walk = std::max({CalcLeastWalk(closure, rover.depot, arm_sites[r]),
                                     timed ? CalcVisitWalk(closure, rover.depot, arm_sites[r], legs[r], least_visits[r], rover.capacity) : 0,
                                     loaded ? CalcLoadedWalk(closure, legs[r], rover.capacity) : 0});
      return capacity_one ? std::max(walk, CalcCapacityOneWalk(closure, rover.depot, lasting)) : walk;
    };
    bound = std::max(bound, arm_work[r] + least_walk(travel[r], timed));  // (b)
    // (d): at the last consumption t_last, floor <= initial + rate * t_last - consumed,
    // since the ceiling only loses energy; the last arm activity (an unload) starts at
    // or after t_last.
    const int64_t consumed =
        fixed_energy[r] + least_walk(energy[r], instants_held || (timed && distinct_sites_apart));
    const int64_t missing = consumed - (rover.initial_level - rover.floor());
    if (missing > 0 && rover.charge_rate > 0) {
      const Time wait = (missing + rover.charge_rate - 1) / rover.charge_rate;
      bound = std::max(bound, wait + rover.unload_duration);
    }
  }
  return bound;
}

}  // namespace roverloop::core
