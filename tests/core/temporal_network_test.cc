#include "core/temporal_network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace roverloop::core {
namespace {

// A distance constraint t(to) - t(from) <= distance, as the reference sees it.
struct Distance {
  PointId from = kOrigin;
  PointId to = kOrigin;
  Time distance = 0;
};

// Earliest and latest times of every point, from the reference.
struct Bounds {
  std::vector<Time> lb;
  std::vector<Time> ub;
};

// A uniform integer in [lo, hi]. Our own draw: std::uniform_int_distribution gives
// different numbers under different standard libraries. The modulo bias is
// negligible for the small ranges used here.
int64_t DrawInt(std::mt19937_64& rng, int64_t lo, int64_t hi) {
  const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
  return lo + static_cast<int64_t>(rng() % span);
}

// True with probability `percent` / 100.
bool DrawPercent(std::mt19937_64& rng, int percent) { return DrawInt(rng, 0, 99) < percent; }

// The reference, from scratch: Bellman-Ford over the origin, the bounds
// 0 <= t(p) <= horizon of every point p != origin (edges origin -> p of length
// horizon and p -> origin of length 0) and `constraints`. ub(p) is the shortest
// distance origin -> p and lb(p) minus the shortest distance p -> origin. Returns
// nullopt when there is a negative cycle. Every point reaches and is reached from
// the origin, so one pass each way sees every cycle.
std::optional<Bounds> CalcReferenceBounds(int num_points, Time horizon,
                                          const std::vector<Distance>& constraints) {
  std::vector<Distance> all = constraints;
  for (PointId p = 1; p < num_points; ++p) {
    all.push_back({kOrigin, p, horizon});
    all.push_back({p, kOrigin, 0});
  }
  const Time kInfinity = int64_t{1} << 60;
  std::vector<Time> from_origin(static_cast<size_t>(num_points), kInfinity);
  std::vector<Time> to_origin(static_cast<size_t>(num_points), kInfinity);
  from_origin[kOrigin] = 0;
  to_origin[kOrigin] = 0;
  // After num_points rounds without a negative cycle nothing changes any more.
  for (int round = 0; round <= num_points; ++round) {
    bool changed = false;
    for (const Distance& c : all) {
      if (from_origin[c.from] < kInfinity && from_origin[c.from] + c.distance < from_origin[c.to]) {
        from_origin[c.to] = from_origin[c.from] + c.distance;
        changed = true;
      }
      if (to_origin[c.to] < kInfinity && to_origin[c.to] + c.distance < to_origin[c.from]) {
        to_origin[c.from] = to_origin[c.to] + c.distance;
        changed = true;
      }
    }
    if (!changed) {
      Bounds bounds;
      bounds.ub = from_origin;
      for (Time d : to_origin) bounds.lb.push_back(-d);
      return bounds;
    }
  }
  return std::nullopt;
}

// Every bound of `network` against `expected`.
::testing::AssertionResult BoundsEqual(const TemporalNetwork& network, const Bounds& expected) {
  if (network.num_points() != static_cast<int>(expected.lb.size())) {
    return ::testing::AssertionFailure() << "num_points " << network.num_points() << " != "
                                         << expected.lb.size();
  }
  for (PointId p = 0; p < network.num_points(); ++p) {
    if (network.lb(p) != expected.lb[p] || network.ub(p) != expected.ub[p]) {
      return ::testing::AssertionFailure()
             << "point " << p << ": network [" << network.lb(p) << ", " << network.ub(p)
             << "], reference [" << expected.lb[p] << ", " << expected.ub[p] << "]";
    }
  }
  return ::testing::AssertionSuccess();
}

Bounds BoundsOf(const TemporalNetwork& network) {
  Bounds bounds;
  for (PointId p = 0; p < network.num_points(); ++p) {
    bounds.lb.push_back(network.lb(p));
    bounds.ub.push_back(network.ub(p));
  }
  return bounds;
}

// Drives a TemporalNetwork and the reference side by side and checks them after
// every operation. A twin network receives only the operations that succeed: it
// must hand out the same edge ids and bounds, which shows that a rejected post
// leaves no trace (not even in the free edge ids).
class CheckedNetwork {
 public:
  CheckedNetwork(int num_points, Time horizon) : network_(horizon), twin_(horizon) {
    for (int i = 1; i < num_points; ++i) {
      network_.AddPoint();
      twin_.AddPoint();
    }
  }

  const TemporalNetwork& network() const { return network_; }
  int num_live() const { return static_cast<int>(live_.size()); }
  int num_accepted() const { return num_accepted_; }
  int num_rejected() const { return num_rejected_; }

  // Posts one distance; checks acceptance against the reference and all bounds.
  void Post(PointId from, PointId to, Time distance) {
    SCOPED_TRACE(Describe("Post", from, to, distance));
    std::vector<Distance> candidate = LiveConstraints();
    candidate.push_back({from, to, distance});
    const std::optional<Bounds> expected = Reference(candidate);
    const Bounds before = BoundsOf(network_);
    const int edges_before = network_.num_edges();
    const EdgeId e = network_.Post(from, to, distance);
    if (!expected.has_value()) {
      ++num_rejected_;
      EXPECT_EQ(e, kNoEdge) << "the reference finds a negative cycle";
      EXPECT_TRUE(BoundsEqual(network_, before));
      EXPECT_EQ(network_.num_edges(), edges_before);
      return;
    }
    ++num_accepted_;
    ASSERT_NE(e, kNoEdge) << "the reference finds the network consistent";
    EXPECT_EQ(live_.count(e), 0u) << "edge id " << e << " is already live";
    live_[e] = {from, to, distance};
    EXPECT_EQ(twin_.Post(from, to, distance), e);
    CheckAll(*expected);
  }

  // Posts `batch` at once; all or nothing. The twin posts them one by one and must
  // give the same ids and bounds.
  void PostAll(const std::vector<Distance>& batch) {
    SCOPED_TRACE("PostAll " + std::to_string(batch.size()) + " distances");
    std::vector<Distance> candidate = LiveConstraints();
    candidate.insert(candidate.end(), batch.begin(), batch.end());
    const std::optional<Bounds> expected = Reference(candidate);
    const Bounds before = BoundsOf(network_);
    const int edges_before = network_.num_edges();
    std::vector<TemporalNetwork::Distance> distances;
    for (const Distance& d : batch) distances.push_back({d.from, d.to, d.distance});
    std::vector<EdgeId> edges = {kNoEdge};
    const bool ok = network_.PostAll(distances, edges);
    if (!expected.has_value()) {
      ++num_rejected_;
      EXPECT_FALSE(ok) << "the reference finds a negative cycle";
      EXPECT_TRUE(edges.empty());
      EXPECT_TRUE(BoundsEqual(network_, before));
      EXPECT_EQ(network_.num_edges(), edges_before);
      return;
    }
    ++num_accepted_;
    ASSERT_TRUE(ok) << "the reference finds the network consistent";
    ASSERT_EQ(edges.size(), batch.size());
    for (size_t i = 0; i < batch.size(); ++i) {
      EXPECT_EQ(live_.count(edges[i]), 0u) << "edge id " << edges[i] << " is already live";
      live_[edges[i]] = batch[i];
      EXPECT_EQ(twin_.Post(batch[i].from, batch[i].to, batch[i].distance), edges[i]);
    }
    CheckAll(*expected);
  }

  // Posts lo <= t(to) - t(from) <= hi; all or nothing.
  void PostInterval(PointId from, PointId to, Time lo, Time hi) {
    SCOPED_TRACE(Describe("PostInterval", from, to, lo) + " hi " + std::to_string(hi));
    std::vector<Distance> candidate = LiveConstraints();
    if (hi < kNoBound) candidate.push_back({from, to, hi});
    if (lo > -kNoBound) candidate.push_back({to, from, -lo});
    const std::optional<Bounds> expected = Reference(candidate);
    const Bounds before = BoundsOf(network_);
    const int edges_before = network_.num_edges();
    EdgeId edges[2] = {kNoEdge, kNoEdge};
    const bool ok = network_.PostInterval(from, to, lo, hi, edges);
    if (!expected.has_value()) {
      ++num_rejected_;
      EXPECT_FALSE(ok);
      EXPECT_TRUE(BoundsEqual(network_, before));
      EXPECT_EQ(network_.num_edges(), edges_before);
      return;
    }
    ++num_accepted_;
    ASSERT_TRUE(ok);
    EXPECT_EQ(edges[0] != kNoEdge, hi < kNoBound);
    EXPECT_EQ(edges[1] != kNoEdge, lo > -kNoBound);
    if (edges[0] != kNoEdge) live_[edges[0]] = {from, to, hi};
    if (edges[1] != kNoEdge) live_[edges[1]] = {to, from, -lo};
    EdgeId twin_edges[2] = {kNoEdge, kNoEdge};
    EXPECT_TRUE(twin_.PostInterval(from, to, lo, hi, twin_edges));
    EXPECT_EQ(twin_edges[0], edges[0]);
    EXPECT_EQ(twin_edges[1], edges[1]);
    CheckAll(*expected);
  }

  // Lowers the horizon; all or nothing, like a post.
  void TightenHorizon(Time horizon) {
    SCOPED_TRACE("TightenHorizon " + std::to_string(horizon));
    const Time old_horizon = network_.horizon();
    const std::optional<Bounds> expected = CalcReferenceBounds(
        network_.num_points(), std::min(horizon, old_horizon), LiveConstraints());
    const Bounds before = BoundsOf(network_);
    const bool ok = network_.TightenHorizon(horizon);
    if (!expected.has_value()) {
      ++num_rejected_;
      EXPECT_FALSE(ok);
      EXPECT_TRUE(BoundsEqual(network_, before));
      EXPECT_EQ(network_.horizon(), old_horizon);
      return;
    }
    ++num_accepted_;
    ASSERT_TRUE(ok);
    EXPECT_EQ(network_.horizon(), std::min(horizon, old_horizon));
    EXPECT_TRUE(twin_.TightenHorizon(horizon));
    CheckAll(*expected);
  }

  // Retracts each live edge with probability `percent` / 100 (at least one).
  void RetractSome(std::mt19937_64& rng, int percent) {
    if (live_.empty()) return;
    std::vector<EdgeId> chosen;
    for (const auto& [e, c] : live_) {
      if (DrawPercent(rng, percent)) chosen.push_back(e);
    }
    if (chosen.empty()) {
      auto it = live_.begin();
      std::advance(it, DrawInt(rng, 0, static_cast<int64_t>(live_.size()) - 1));
      chosen.push_back(it->first);
    }
    // Shuffle so the network does not always see ids in increasing order.
    for (size_t i = chosen.size(); i > 1; --i) {
      std::swap(chosen[i - 1], chosen[static_cast<size_t>(DrawInt(rng, 0, static_cast<int64_t>(i) - 1))]);
    }
    Retract(chosen);
  }

  void Retract(const std::vector<EdgeId>& chosen) {
    SCOPED_TRACE("Retract " + std::to_string(chosen.size()) + " edges");
    for (EdgeId e : chosen) live_.erase(e);
    network_.Retract(chosen);
    twin_.Retract(chosen);
    const std::optional<Bounds> expected = Reference(LiveConstraints());
    ASSERT_TRUE(expected.has_value()) << "retracting cannot make a network inconsistent";
    CheckAll(*expected);
  }

 private:
  std::vector<Distance> LiveConstraints() const {
    std::vector<Distance> constraints;
    for (const auto& [e, c] : live_) constraints.push_back(c);
    return constraints;
  }

  std::optional<Bounds> Reference(const std::vector<Distance>& constraints) const {
    return CalcReferenceBounds(network_.num_points(), network_.horizon(), constraints);
  }

  static std::string Describe(const char* op, PointId from, PointId to, Time d) {
    return std::string(op) + " " + std::to_string(from) + " -> " + std::to_string(to) + " " +
           std::to_string(d);
  }

  void CheckAll(const Bounds& expected) {
    EXPECT_TRUE(BoundsEqual(network_, expected));
    EXPECT_TRUE(BoundsEqual(twin_, expected));
    EXPECT_EQ(network_.num_edges(), num_live());
    for (const auto& [e, c] : live_) {
      const TemporalNetwork::Edge& edge = network_.edge(e);
      EXPECT_TRUE(edge.live && edge.from == c.from && edge.to == c.to &&
                  edge.distance == c.distance)
          << "edge " << e;
    }
  }

  TemporalNetwork network_;
  TemporalNetwork twin_;
  std::map<EdgeId, Distance> live_;  // ordered: retraction draws are deterministic
  int num_accepted_ = 0;
  int num_rejected_ = 0;
};

// Two distinct points drawn uniformly, the origin included.
std::pair<PointId, PointId> DrawPair(std::mt19937_64& rng, int num_points) {
  const PointId from = static_cast<PointId>(DrawInt(rng, 0, num_points - 1));
  PointId to = static_cast<PointId>(DrawInt(rng, 0, num_points - 2));
  if (to >= from) ++to;
  return {from, to};
}

// ---------------------------------------------------------------------------
// Hand-checked cases.

TEST(TemporalNetworkTest, NewPointsSpanTheHorizon) {
  TemporalNetwork net(100);
  EXPECT_EQ(net.num_points(), 1);
  EXPECT_EQ(net.lb(kOrigin), 0);
  EXPECT_EQ(net.ub(kOrigin), 0);
  EXPECT_EQ(net.AddPoint(), 1);
  EXPECT_EQ(net.AddPoint(), 2);
  EXPECT_EQ(net.lb(2), 0);
  EXPECT_EQ(net.ub(2), 100);
  EXPECT_EQ(net.num_edges(), 0);
}

TEST(TemporalNetworkTest, ChainHasExactBounds) {
  // a --[10,10]--> b --[5,20]--> c in [0, 100].
  TemporalNetwork net(100);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  const PointId c = net.AddPoint();
  ASSERT_TRUE(net.PostInterval(a, b, 10, 10));
  ASSERT_TRUE(net.PostInterval(b, c, 5, 20));
  EXPECT_EQ(net.num_edges(), 4);
  EXPECT_EQ(net.lb(a), 0);
  EXPECT_EQ(net.lb(b), 10);
  EXPECT_EQ(net.lb(c), 15);
  EXPECT_EQ(net.ub(c), 100);
  EXPECT_EQ(net.ub(b), 95);
  EXPECT_EQ(net.ub(a), 85);
  // A release date on a moves the whole chain.
  ASSERT_TRUE(net.PostInterval(kOrigin, a, 30, kNoBound));
  EXPECT_EQ(net.lb(b), 40);
  EXPECT_EQ(net.lb(c), 45);
  // A deadline on c pulls ub back along the chain; c may still lag b by up to 20.
  ASSERT_NE(net.Post(kOrigin, c, 60), kNoEdge);
  EXPECT_EQ(net.ub(c), 60);
  EXPECT_EQ(net.ub(b), 55);
  EXPECT_EQ(net.ub(a), 45);
  // A deadline earlier than the chain allows (lb(c) = 45) is refused.
  EXPECT_EQ(net.Post(kOrigin, c, 44), kNoEdge);
  EXPECT_EQ(net.ub(c), 60);
  EXPECT_EQ(net.ub(a), 45);
  EXPECT_EQ(net.num_edges(), 6);
}

TEST(TemporalNetworkTest, CycleThroughTheOrigin) {
  TemporalNetwork net(100);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  // 20 <= t(a) <= 30: the cycle origin -> a -> origin has length 30 - 20 >= 0.
  ASSERT_NE(net.Post(kOrigin, a, 30), kNoEdge);
  ASSERT_NE(net.Post(a, kOrigin, -20), kNoEdge);
  EXPECT_EQ(net.lb(a), 20);
  EXPECT_EQ(net.ub(a), 30);
  // t(b) <= 40 and t(b) >= t(a) + 15.
  ASSERT_NE(net.Post(kOrigin, b, 40), kNoEdge);
  ASSERT_NE(net.Post(b, a, -15), kNoEdge);
  EXPECT_EQ(net.lb(b), 35);
  EXPECT_EQ(net.ub(b), 40);
  EXPECT_EQ(net.ub(a), 25);
  // Cycle origin -> b -> a -> origin: 34 - 15 - 20 = -1.
  EXPECT_EQ(net.Post(kOrigin, b, 34), kNoEdge);
  // Cycle origin -> a -> origin: 19 - 20 = -1.
  EXPECT_EQ(net.Post(kOrigin, a, 19), kNoEdge);
  // Length exactly 0 is consistent and fixes the point.
  ASSERT_NE(net.Post(kOrigin, b, 35), kNoEdge);
  EXPECT_EQ(net.lb(b), 35);
  EXPECT_EQ(net.ub(b), 35);
  EXPECT_EQ(net.lb(a), 20);
  EXPECT_EQ(net.ub(a), 20);
  EXPECT_EQ(net.num_edges(), 5);
}

TEST(TemporalNetworkTest, NegativeCycleAwayFromTheOrigin) {
  TemporalNetwork net(1000);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  const PointId c = net.AddPoint();
  ASSERT_NE(net.Post(a, b, 5), kNoEdge);
  ASSERT_NE(net.Post(b, c, -3), kNoEdge);
  // a -> b -> c -> a: 5 - 3 - 3 = -1.
  EXPECT_EQ(net.Post(c, a, -3), kNoEdge);
  EXPECT_EQ(net.num_edges(), 2);
  EXPECT_EQ(net.lb(a), 0);
  EXPECT_EQ(net.lb(c), 0);
  EXPECT_EQ(net.ub(c), 997);
  EXPECT_EQ(net.ub(a), 1000);
  // Length 0: a, b, c rigidly linked, c = a + 2, b = a + 5.
  ASSERT_NE(net.Post(c, a, -2), kNoEdge);
  EXPECT_EQ(net.lb(b), 5);
  EXPECT_EQ(net.lb(c), 2);
  EXPECT_EQ(net.ub(a), 995);
  EXPECT_EQ(net.ub(c), 997);
  EXPECT_EQ(net.ub(b), 1000);
}

TEST(TemporalNetworkTest, PostAllFindsANegativeCycleAwayFromTheOrigin) {
  TemporalNetwork net(1000);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  const PointId c = net.AddPoint();
  std::vector<EdgeId> edges;
  // a -> b -> c -> a: 5 - 3 - 3 = -1, no edge through the origin.
  const TemporalNetwork::Distance cycle[] = {{a, b, 5}, {b, c, -3}, {c, a, -3}};
  EXPECT_FALSE(net.PostAll(cycle, edges));
  EXPECT_TRUE(edges.empty());
  EXPECT_EQ(net.num_edges(), 0);
  for (PointId p : {a, b, c}) {
    EXPECT_EQ(net.lb(p), 0);
    EXPECT_EQ(net.ub(p), 1000);
  }
  // Length 0 is consistent: the ids and bounds of three posts in a row.
  const TemporalNetwork::Distance rigid[] = {{a, b, 5}, {b, c, -3}, {c, a, -2}};
  ASSERT_TRUE(net.PostAll(rigid, edges));
  EXPECT_EQ(edges, (std::vector<EdgeId>{0, 1, 2}));
  EXPECT_EQ(net.lb(b), 5);
  EXPECT_EQ(net.lb(c), 2);
  EXPECT_EQ(net.ub(a), 995);
  EXPECT_EQ(net.ub(c), 997);
  EXPECT_EQ(net.ub(b), 1000);
}

TEST(TemporalNetworkTest, HorizonBoundsEveryPoint) {
  TemporalNetwork net(100);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  // t(a) >= 150 > horizon.
  EXPECT_FALSE(net.PostInterval(kOrigin, a, 150, kNoBound));
  // t(a) <= -1 < 0.
  EXPECT_EQ(net.Post(kOrigin, a, -1), kNoEdge);
  // t(b) - t(a) >= 101 cannot fit in [0, 100].
  EXPECT_EQ(net.Post(b, a, -101), kNoEdge);
  ASSERT_NE(net.Post(b, a, -100), kNoEdge);
  EXPECT_EQ(net.lb(b), 100);
  EXPECT_EQ(net.ub(a), 0);
  EXPECT_EQ(net.num_edges(), 1);
}

TEST(TemporalNetworkTest, RetractRestoresBoundsAndReusesIds) {
  TemporalNetwork net(100);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  const EdgeId release = net.Post(a, kOrigin, -10);
  const EdgeId lag = net.Post(b, a, -20);
  ASSERT_NE(release, kNoEdge);
  ASSERT_NE(lag, kNoEdge);
  EXPECT_EQ(net.lb(b), 30);
  EXPECT_EQ(net.ub(a), 80);
  const EdgeId retracted[] = {release};
  net.Retract(retracted);
  EXPECT_EQ(net.num_edges(), 1);
  EXPECT_FALSE(net.edge(release).live);
  EXPECT_EQ(net.lb(a), 0);
  EXPECT_EQ(net.lb(b), 20);
  EXPECT_EQ(net.ub(a), 80);
  // The freed id is handed out again.
  EXPECT_EQ(net.Post(kOrigin, b, 50), release);
  EXPECT_EQ(net.ub(a), 30);
  // kNoEdge entries are skipped.
  const EdgeId all[] = {kNoEdge, lag, release};
  net.Retract(all);
  EXPECT_EQ(net.num_edges(), 0);
  EXPECT_EQ(net.lb(b), 0);
  EXPECT_EQ(net.ub(a), 100);
}

// The change log names exactly the points whose bounds moved since it was last taken:
// posts that move them, none for a refused post; a retraction counts as everything.
TEST(TemporalNetworkTest, ChangeLogNamesEveryMovedPoint) {
  std::mt19937_64 prng(11);
  TemporalNetwork net(200);
  for (int p = 0; p < 30; ++p) net.AddPoint();
  std::vector<PointId> changed;
  EXPECT_FALSE(net.TakeChanges(changed)) << "off: nothing is logged";
  net.LogChanges(true);
  EXPECT_TRUE(net.TakeChanges(changed)) << "turned on, every point counts as changed";
  std::vector<EdgeId> posted;
  int moved_posts = 0;
  for (int step = 0; step < 300; ++step) {
    std::vector<Time> lb(31), ub(31);
    for (PointId p = 0; p < 31; ++p) {
      lb[p] = net.lb(p);
      ub[p] = net.ub(p);
    }
    const PointId from = static_cast<PointId>(prng() % 31);
    const PointId to = static_cast<PointId>((from + 1 + prng() % 30) % 31);
    const EdgeId e = net.Post(from, to, static_cast<Time>(prng() % 40) - 15);
    if (e != kNoEdge) posted.push_back(e);
    ASSERT_FALSE(net.TakeChanges(changed));
    std::vector<PointId> expected;
    for (PointId p = 0; p < 31; ++p) {
      if (net.lb(p) != lb[p] || net.ub(p) != ub[p]) expected.push_back(p);
    }
    std::sort(changed.begin(), changed.end());
    EXPECT_EQ(changed, expected) << "step " << step;
    moved_posts += !expected.empty();
  }
  EXPECT_GT(moved_posts, 20);
  net.Retract(std::span<const EdgeId>(posted.data(), 1));
  EXPECT_TRUE(net.TakeChanges(changed));
  EXPECT_FALSE(net.TakeChanges(changed));
  EXPECT_TRUE(changed.empty());
  net.LogChanges(false);
  net.Post(kOrigin, 5, 1);
  EXPECT_FALSE(net.TakeChanges(changed));
  EXPECT_TRUE(changed.empty());
}

TEST(TemporalNetworkTest, PostIntervalIsAllOrNothing) {
  TemporalNetwork net(100);
  const PointId a = net.AddPoint();
  const PointId b = net.AddPoint();
  ASSERT_NE(net.Post(kOrigin, a, 50), kNoEdge);  // t(a) <= 50
  ASSERT_NE(net.Post(b, kOrigin, -60), kNoEdge);  // t(b) >= 60
  const EdgeId next_id = 2;
  // hi = 100 alone is fine and would be posted first, but lo = 101 cannot be met:
  // nothing of the interval stays.
  EdgeId edges[2] = {7, 7};
  EXPECT_FALSE(net.PostInterval(a, b, 101, 100));  // lo > hi
  EXPECT_FALSE(net.PostInterval(b, a, 0, 0));  // t(a) = t(b), but t(a) <= 50 < 60 <= t(b)
  EXPECT_FALSE(net.PostInterval(a, b, 10, -5, edges));
  EXPECT_FALSE(net.PostInterval(kOrigin, a, 51, 60, edges));  // hi side fine, lo side not
  EXPECT_EQ(net.num_edges(), 2);
  EXPECT_EQ(net.lb(a), 0);
  EXPECT_EQ(net.ub(a), 50);
  EXPECT_EQ(net.lb(b), 60);
  EXPECT_EQ(net.ub(b), 100);
  // Nothing leaked: the next edges get the next ids.
  ASSERT_TRUE(net.PostInterval(a, b, 30, 40, edges));
  EXPECT_EQ(edges[0], next_id);
  EXPECT_EQ(edges[1], next_id + 1);
  EXPECT_EQ(net.lb(a), 20);
  EXPECT_EQ(net.ub(b), 90);
  // One-sided intervals post one edge and report kNoEdge for the other.
  ASSERT_TRUE(net.PostInterval(a, b, -kNoBound, 45, edges));
  EXPECT_EQ(edges[0], next_id + 2);
  EXPECT_EQ(edges[1], kNoEdge);
  ASSERT_TRUE(net.PostInterval(a, b, 0, kNoBound, edges));
  EXPECT_EQ(edges[0], kNoEdge);
  EXPECT_EQ(edges[1], next_id + 3);
  // A point against itself is checked, never posted.
  EXPECT_TRUE(net.PostInterval(a, a, -1, 1, edges));
  EXPECT_EQ(edges[0], kNoEdge);
  EXPECT_EQ(edges[1], kNoEdge);
  EXPECT_FALSE(net.PostInterval(a, a, 1, 2));
  EXPECT_EQ(net.num_edges(), 6);
}

TEST(TemporalNetworkTest, MakeTemporalNetworkPostsDurationsAndConstraints) {
  Model model;
  const ActivityId drive = model.AddActivity("drive", 10);
  const ActivityId drill = model.AddActivity("drill", 5);
  model.AddPrecedence(EndOf(drive), StartOf(drill), 3);
  model.horizon = 50;
  bool consistent = false;
  const TemporalNetwork net = MakeTemporalNetwork(model, &consistent);
  ASSERT_TRUE(consistent);
  EXPECT_EQ(net.num_points(), model.num_points());
  EXPECT_EQ(net.lb(StartOf(drill)), 13);
  EXPECT_EQ(net.lb(EndOf(drill)), 18);
  EXPECT_EQ(net.ub(EndOf(drill)), 50);
  EXPECT_EQ(net.ub(StartOf(drive)), 32);
  // A lag that no schedule in [0, 50] meets.
  model.AddPrecedence(EndOf(drive), StartOf(drill), 40);
  MakeTemporalNetwork(model, &consistent);
  EXPECT_FALSE(consistent);
}

TEST(TemporalNetworkTest, ReferenceAgreesWithHandComputedBounds) {
  // The reference itself, on the chain above: a = 1, b = 2, c = 3.
  const std::optional<Bounds> bounds =
      CalcReferenceBounds(4, 100, {{1, 2, 10}, {2, 1, -10}, {2, 3, 20}, {3, 2, -5}});
  ASSERT_TRUE(bounds.has_value());
  EXPECT_EQ(bounds->lb, (std::vector<Time>{0, 0, 10, 15}));
  EXPECT_EQ(bounds->ub, (std::vector<Time>{0, 85, 95, 100}));
  EXPECT_FALSE(CalcReferenceBounds(3, 100, {{1, 2, 5}, {2, 1, -6}}).has_value());
  EXPECT_FALSE(CalcReferenceBounds(2, 100, {{1, 0, -101}}).has_value());
}

// ---------------------------------------------------------------------------
// Properties over seeded random networks.

// Dense small networks with arbitrary distances and now and then a lower horizon:
// negative cycles are common.
TEST(TemporalNetworkPropertyTest, DenseSmallNetworksMatchReference) {
  int rejected = 0;
  int accepted = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const int num_points = static_cast<int>(DrawInt(rng, 3, 9));
    const Time horizon = DrawInt(rng, 0, 60);
    CheckedNetwork checked(num_points, horizon);
    for (int op = 0; op < 80; ++op) {
      const auto [from, to] = DrawPair(rng, num_points);
      const int kind = static_cast<int>(DrawInt(rng, 0, 99));
      if (kind < 4) {
        // Rarely, so that most of the run keeps a wide horizon.
        checked.TightenHorizon(DrawInt(rng, 0, horizon + 5));
      } else if (kind < 60) {
        checked.Post(from, to, DrawInt(rng, -horizon / 2 - 5, horizon + 5));
      } else if (kind < 85) {
        const Time lo = DrawPercent(rng, 20) ? -kNoBound : DrawInt(rng, -20, horizon / 2);
        const Time hi = DrawPercent(rng, 20) ? kNoBound : lo + DrawInt(rng, -2, 20);
        checked.PostInterval(from, to, lo, hi);
      } else {
        checked.RetractSome(rng, 30);
      }
      if (HasFailure()) return;
    }
    rejected += checked.num_rejected();
    accepted += checked.num_accepted();
  }
  // The generator must exercise both outcomes in quantity.
  EXPECT_GT(rejected, 500);
  EXPECT_GT(accepted, 1000);
}

// PostAll of 1-8 distances at once, between single posts, horizons and retractions.
TEST(TemporalNetworkPropertyTest, PostAllMatchesReferenceAndOneByOne) {
  int rejected = 0;
  int accepted = 0;
  for (uint64_t seed = 200; seed < 260; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const int num_points = static_cast<int>(DrawInt(rng, 3, 12));
    const Time horizon = DrawInt(rng, 0, 80);
    CheckedNetwork checked(num_points, horizon);
    for (int op = 0; op < 60; ++op) {
      const int kind = static_cast<int>(DrawInt(rng, 0, 99));
      if (kind < 3) {
        checked.TightenHorizon(DrawInt(rng, 0, horizon + 5));
      } else if (kind < 70) {
        std::vector<Distance> batch(static_cast<size_t>(DrawInt(rng, 1, 8)));
        for (Distance& d : batch) {
          const auto [from, to] = DrawPair(rng, num_points);
          d = {from, to, DrawInt(rng, -horizon / 3 - 3, horizon + 5)};
        }
        checked.PostAll(batch);
      } else if (kind < 85) {
        const auto [from, to] = DrawPair(rng, num_points);
        checked.Post(from, to, DrawInt(rng, -horizon / 2 - 5, horizon + 5));
      } else {
        checked.RetractSome(rng, 30);
      }
      if (HasFailure()) return;
    }
    rejected += checked.num_rejected();
    accepted += checked.num_accepted();
  }
  EXPECT_GT(rejected, 300);
  EXPECT_GT(accepted, 600);
}

// Networks with a hidden feasible schedule: every constraint admits it, so every
// post must be accepted, however tight.
TEST(TemporalNetworkPropertyTest, ConsistentNetworksAcceptEveryPost) {
  for (uint64_t seed = 100; seed < 130; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const int num_points = static_cast<int>(DrawInt(rng, 2, 40));
    const Time horizon = DrawInt(rng, 10, 500);
    std::vector<Time> schedule(static_cast<size_t>(num_points), 0);
    for (PointId p = 1; p < num_points; ++p) schedule[p] = DrawInt(rng, 0, horizon);
    CheckedNetwork checked(num_points, horizon);
    for (int op = 0; op < 150; ++op) {
      const auto [from, to] = DrawPair(rng, num_points);
      const Time gap = schedule[to] - schedule[from];
      if (DrawPercent(rng, 70)) {
        // Slack 0 half the time: the schedule is then forced.
        checked.Post(from, to, gap + (DrawPercent(rng, 50) ? 0 : DrawInt(rng, 0, 30)));
      } else if (DrawPercent(rng, 80)) {
        checked.PostInterval(from, to, gap - DrawInt(rng, 0, 5), gap + DrawInt(rng, 0, 5));
      } else {
        checked.RetractSome(rng, 15);
      }
      if (HasFailure()) return;
    }
    EXPECT_EQ(checked.num_rejected(), 0);
    // The hidden schedule lies within all bounds.
    for (PointId p = 0; p < num_points; ++p) {
      EXPECT_LE(checked.network().lb(p), schedule[p]);
      EXPECT_GE(checked.network().ub(p), schedule[p]);
    }
  }
}

// Larger sparse networks (~200 points) shaped like a schedule: chains of 10
// points with lags (jobs), then interleaved maximum lags within a chain and
// precedences across chains (which close cycles when they contradict), release
// dates, deadlines, intervals, lower horizons and retractions.
TEST(TemporalNetworkPropertyTest, LargeSparseNetworksMatchReference) {
  constexpr int kChainLength = 10;
  int rejected = 0;
  for (uint64_t seed = 1000; seed < 1006; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const int num_chains = static_cast<int>(DrawInt(rng, 18, 22));
    const int num_points = 1 + kChainLength * num_chains;
    const Time horizon = 1500;
    CheckedNetwork checked(num_points, horizon);
    const auto chain_point = [&](int chain, int index) {
      return static_cast<PointId>(1 + chain * kChainLength + index);
    };
    for (int chain = 0; chain < num_chains; ++chain) {
      for (int i = 0; i + 1 < kChainLength; ++i) {
        checked.Post(chain_point(chain, i + 1), chain_point(chain, i), -DrawInt(rng, 0, 20));
      }
    }
    if (HasFailure()) return;
    for (int op = 0; op < 300; ++op) {
      const int kind = static_cast<int>(DrawInt(rng, 0, 99));
      const int chain = static_cast<int>(DrawInt(rng, 0, num_chains - 1));
      const int i = static_cast<int>(DrawInt(rng, 0, kChainLength - 2));
      const int j = static_cast<int>(DrawInt(rng, i + 1, kChainLength - 1));
      if (kind < 20) {
        // The chain from i to j already needs its lags: too small a maximum is a
        // negative cycle.
        checked.Post(chain_point(chain, i), chain_point(chain, j), DrawInt(rng, 0, 10 * (j - i)));
      } else if (kind < 50) {
        // A precedence from one chain to another, with a lag.
        const int other = static_cast<int>(DrawInt(rng, 0, num_chains - 1));
        checked.Post(chain_point(other, j), chain_point(chain, i), -DrawInt(rng, 0, 30));
      } else if (kind < 65) {
        const PointId p = chain_point(chain, i);
        if (DrawPercent(rng, 50)) {
          checked.Post(p, kOrigin, -DrawInt(rng, 0, horizon / 2));  // release date
        } else {
          checked.Post(kOrigin, p, DrawInt(rng, horizon / 4, horizon));  // deadline
        }
      } else if (kind < 80) {
        const auto [from, to] = DrawPair(rng, num_points);
        checked.Post(from, to, DrawInt(rng, -300, 300));
      } else if (kind < 94) {
        const auto [from, to] = DrawPair(rng, num_points);
        const Time lo = DrawInt(rng, -100, 100);
        checked.PostInterval(from, to, lo, lo + DrawInt(rng, 0, 200));
      } else if (kind < 95) {
        checked.TightenHorizon(checked.network().horizon() - DrawInt(rng, 0, 100));
      } else {
        checked.RetractSome(rng, 5);
      }
      if (HasFailure()) return;
    }
    rejected += checked.num_rejected();
    EXPECT_GT(checked.num_live(), num_points / 2);
  }
  EXPECT_GT(rejected, 60);
}

// Batches as a plan's posting makes them (a pile of precedences across chains, many
// more than there are points), where first-in first-out gives way to settling by
// components: with windows (two-point cycles), release dates and deadlines, all met by
// a hidden schedule, except in some batches one constraint against it (a window or a
// precedence that closes a negative cycle, through the origin or not). Each batch is
// checked against the reference and against posting one by one.
TEST(TemporalNetworkPropertyTest, LargeBatchesMatchReference) {
  constexpr int kChainLength = 8;
  int rejected = 0;
  int accepted = 0;
  for (uint64_t seed = 3000; seed < 3012; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const int num_chains = static_cast<int>(DrawInt(rng, 6, 14));
    const int num_points = 1 + kChainLength * num_chains;
    std::vector<Time> hidden(static_cast<size_t>(num_points), 0);  // a schedule every constraint admits
    const auto chain_point = [&](int chain, int index) {
      return static_cast<PointId>(1 + chain * kChainLength + index);
    };
    std::vector<Distance> chains;
    for (int chain = 0; chain < num_chains; ++chain) {
      hidden[static_cast<size_t>(chain_point(chain, 0))] = DrawInt(rng, 0, 500);
      for (int i = 0; i + 1 < kChainLength; ++i) {
        const PointId p = chain_point(chain, i);
        const Time gap = DrawInt(rng, 10, 40);
        hidden[static_cast<size_t>(p + 1)] = hidden[static_cast<size_t>(p)] + gap;
        chains.push_back({static_cast<PointId>(p + 1), p, -DrawInt(rng, 0, gap)});
      }
    }
    const Time horizon = *std::max_element(hidden.begin(), hidden.end()) + DrawInt(rng, 0, 300);
    CheckedNetwork checked(num_points, horizon);
    checked.PostAll(chains);
    if (HasFailure()) return;
    auto at = [&](PointId p) { return hidden[static_cast<size_t>(p)]; };
    for (int op = 0; op < 10; ++op) {
      std::vector<Distance> batch;
      const int size = static_cast<int>(DrawInt(rng, num_points, 4 * num_points));
      for (int k = 0; k < size; ++k) {
        const int kind = static_cast<int>(DrawInt(rng, 0, 99));
        const PointId p = static_cast<PointId>(DrawInt(rng, 1, num_points - 1));
        const PointId q = static_cast<PointId>(DrawInt(rng, 1, num_points - 1));
        if (p == q) continue;
        const auto [early, late] = at(p) <= at(q) ? std::pair(p, q) : std::pair(q, p);
        const Time gap = at(late) - at(early);
        if (kind < 70) {
          batch.push_back({late, early, -DrawInt(rng, 0, gap)});  // early before late, with a lag
        } else if (kind < 85) {
          const Time lo = DrawInt(rng, 0, gap);
          batch.push_back({late, early, -lo});  // a window around the hidden gap
          batch.push_back({early, late, gap + DrawInt(rng, 0, 60)});
        } else if (DrawPercent(rng, 50)) {
          batch.push_back({p, kOrigin, -DrawInt(rng, 0, at(p))});  // release date
        } else {
          batch.push_back({kOrigin, p, at(p) + DrawInt(rng, 0, horizon - at(p))});  // deadline
        }
      }
      if (DrawPercent(rng, 40)) {
        const PointId p = static_cast<PointId>(DrawInt(rng, 1, num_points - 1));
        const PointId q = static_cast<PointId>(DrawInt(rng, 1, num_points - 1));
        if (DrawPercent(rng, 50) && p != q) {
          // Less than the hidden gap from p to q: a cycle with the rest, or not.
          batch.push_back({p, q, at(q) - at(p) - DrawInt(rng, 1, 200)});
        } else {
          batch.push_back({kOrigin, p, at(p) - DrawInt(rng, 1, 200)});  // a deadline before it
        }
        std::swap(batch.back(), batch[static_cast<size_t>(DrawInt(rng, 0, static_cast<int64_t>(batch.size()) - 1))]);
      }
      checked.PostAll(batch);
      if (HasFailure()) return;
      if (DrawPercent(rng, 25)) checked.RetractSome(rng, 20);
      if (HasFailure()) return;
    }
    rejected += checked.num_rejected();
    accepted += checked.num_accepted();
  }
  EXPECT_GT(rejected, 20);
  EXPECT_GT(accepted, 40);
}

// Retraction on a network of 5000 points, where RecomputeAll's queue wraps around
// or compacts many times: 100 chains of 50 points with lags, release dates and
// precedences across chains, checked against the reference after each retraction.
TEST(TemporalNetworkPropertyTest, LargeNetworksRetractMatchesReference) {
  constexpr int kChains = 100;
  constexpr int kChainLength = 50;
  constexpr Time kHorizon = 100000;
  std::mt19937_64 rng(4096);
  TemporalNetwork net(kHorizon);
  std::map<EdgeId, Distance> live;
  const auto post = [&](PointId from, PointId to, Time distance) {
    const EdgeId e = net.Post(from, to, distance);
    if (e != kNoEdge) live[e] = {from, to, distance};
  };
  for (int i = 0; i < kChains * kChainLength; ++i) net.AddPoint();
  for (int chain = 0; chain < kChains; ++chain) {
    for (int i = 0; i + 1 < kChainLength; ++i) {
      const PointId p = static_cast<PointId>(1 + chain * kChainLength + i);
      post(p + 1, p, -DrawInt(rng, 1, 20));
    }
    post(static_cast<PointId>(1 + chain * kChainLength), kOrigin, -DrawInt(rng, 0, 500));
  }
  for (int k = 0; k < 2000; ++k) {
    const PointId from = static_cast<PointId>(DrawInt(rng, 1, net.num_points() - 1));
    const PointId to = static_cast<PointId>(DrawInt(rng, 1, net.num_points() - 1));
    if (from != to) post(from, to, -DrawInt(rng, 0, 50));
  }
  ASSERT_GT(live.size(), 6000u);
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    std::vector<EdgeId> chosen;
    for (const auto& [e, c] : live) {
      if (DrawPercent(rng, 10)) chosen.push_back(e);
    }
    for (EdgeId e : chosen) live.erase(e);
    net.Retract(chosen);
    std::vector<Distance> constraints;
    for (const auto& [e, c] : live) constraints.push_back(c);
    const std::optional<Bounds> expected =
        CalcReferenceBounds(net.num_points(), kHorizon, constraints);
    ASSERT_TRUE(expected.has_value());
    EXPECT_TRUE(BoundsEqual(net, *expected));
    EXPECT_EQ(net.num_edges(), static_cast<int>(live.size()));
  }
}

}  // namespace
}  // namespace roverloop::core
