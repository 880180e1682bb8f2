#pragma once
/// A partial-order schedule under Precedence Constraint Posting: the temporal network
/// of a Model plus the precedences the solver has posted on top of it, which can be
/// retracted (IFLAT) without touching the problem's own constraints.

#include <chrono>
#include <span>
#include <vector>

#include "core/model.h"
#include "core/random.h"
#include "core/status.h"
#include "core/temporal_network.h"

namespace roverloop::core {

/// A solver-posted precedence `t(to) - t(from) >= lag`.
struct Precedence {
  PointId from = kOrigin;
  PointId to = kOrigin;
  Time lag = 0;
  bool operator==(const Precedence&) const = default;
};

class PartialOrderSchedule {
 public:
  /// The network of `model` with no solver precedence. Error when the model's own
  /// temporal constraints are inconsistent within its horizon, or when `deadline`
  /// passes while the network is built (MakeTemporalNetwork).
  static StatusOr<PartialOrderSchedule> Make(const Model& model,
                                             std::chrono::steady_clock::time_point deadline =
                                                 std::chrono::steady_clock::time_point::max());

  const Model& model() const { return *model_; }
  const TemporalNetwork& network() const { return network_; }

  /// Posts a solver precedence. Returns false (and changes nothing) when it would make
  /// the network inconsistent. `with`, an index into posted(), joins it to that
  /// precedence's group: precedences posted together as one decision are retracted
  /// together (-1: a group of its own).
  bool Post(const Precedence& precedence, int with = -1);
  /// Posts all of `precedences`, each a group of its own, propagating once
  /// (TemporalNetwork::PostAll): the same as posting them one by one when together
  /// they are consistent. Returns false, changing nothing, when they are not.
  bool PostAll(std::span<const Precedence> precedences);
  /// Posts precedences kept from another schedule of (a version of) this model, each a
  /// group of its own, in order; one that names a point the model does not have, or
  /// that the network (with those kept before it) cannot take, is dropped. All at once,
  /// propagated once, when together they fit (the usual case); else one by one. The
  /// result is that of posting them one by one. Returns how many were dropped.
  int PostKept(std::span<const Precedence> precedences);
  /// Lowers the horizon (TemporalNetwork::TightenHorizon); false when it cannot be met.
  bool TightenHorizon(Time horizon) { return network_.TightenHorizon(horizon); }
  /// The network's change log (TemporalNetwork::LogChanges, TakeChanges).
  void LogChanges(bool on) { network_.LogChanges(on); }
  bool TakeChanges(std::vector<PointId>& points) { return network_.TakeChanges(points); }
  int num_posted() const { return static_cast<int>(posted_.size()); }
  const Precedence& posted(int i) const { return posted_[i].precedence; }
  /// Every solver precedence, in posted() order.
  std::vector<Precedence> AllPosted() const;
  /// Retracts the solver precedences at `indices` (into posted()) and every other one
  /// of their groups; the others keep their relative order.
  void Retract(std::span<const int> indices);

  /// Earliest time of a point / of an activity's start and end.
  Time lb(PointId p) const { return network_.lb(p); }
  Time ub(PointId p) const { return network_.ub(p); }
  /// The latest earliest end of all activities.
  Time CalcMakespan() const;
  /// The earliest-start schedule (every start at its lb).
  Schedule EarliestSchedule() const;

  /// The solver precedences on one critical path of the earliest-start schedule: walk
  /// back from the latest end along constraints that hold each earliest time up;
  /// where several do, `prng` picks one. Returns indices into posted().
  std::vector<int> CriticalPosted(Prng& prng) const;

 private:
  struct Posted {
    Precedence precedence;
    EdgeId edge = kNoEdge;
    int64_t group = 0;
  };
  PartialOrderSchedule(const Model* model, TemporalNetwork network)
      : model_(model), network_(std::move(network)) {}

  const Model* model_;
  TemporalNetwork network_;
  std::vector<Posted> posted_;
  std::vector<int> posted_of_edge_;  // EdgeId -> index in posted_, or -1
  void Remember(const Precedence& precedence, EdgeId edge, int with);
  int64_t next_group_ = 0;
};

}  // namespace roverloop::core
