#pragma once
/// Tabu search over machine sequences, the improvement phase after IFLAT for models
/// that are pure sequencing problems (job shop, job shop with setup times).
///
/// A solution is one sequence per unary resource. Its schedule is the earliest-start
/// (longest-path) schedule of the graph whose nodes are the activities and whose arcs
/// are the model's minimum lags plus, between consecutive activities x then y of a
/// sequence, `end(x) + setup(x, y) <= start(y)` (and `start(y) >= initial_setup[class]`).
/// The search walks the critical-block neighbourhood N7 of Zhang, Li, Guan & Rao
/// (2007), which contains N5 of Nowicki & Smutnicki (1996): on one critical path,
/// move an operation inside a block to the front or the back of the block, or move the
/// first or last operation of a block into its interior. Moves are ranked by the
/// head/tail estimate of Balas & Vazacopoulos (1998) (Taillard 1994 for swaps), which
/// takes setup times into account, and the chosen move is then evaluated exactly,
/// incrementally, on the SequenceGraph (core/sequence_graph.h): the topological order
/// is repaired around the one reversed arc (Pearce & Kelly 2006) and only heads and
/// tails that can change are recomputed. A
/// tabu list forbids re-creating recently reversed arcs for a tenure drawn at random;
/// a tabu move is allowed when it gives a makespan below the best (aspiration). After a
/// stall the search restarts from an elite solution with a small random perturbation,
/// which plays the role of TSAB's back-jump list (Nowicki & Smutnicki 1996).

#include <cstdint>

#include "core/model.h"

namespace roverloop::core {

/// True when `model` is a pure sequencing problem that RunTabuSearch accepts: no
/// cumulative resources and no reservoirs; every activity has a duration >= 0 and
/// lies on at most one unary resource (listed once); the unary resources are well
/// formed (with setups: one class per activity, a square setup matrix that covers every
/// class, initial_setup empty or one entry per class); every temporal constraint is a
/// minimum lag (`hi == kNoBound`, `lo >= 0`) between existing points and does not end
/// at the origin; and the lags between distinct activities form no cycle (a lag of an
/// activity onto itself must be implied by its duration). Job shops, with or without
/// setup times, are sequencing models.
bool IsSequencingModel(const Model& model);

/// Limits and seed of RunTabuSearch. The run is deterministic for a given seed and
/// iteration limit; `time_limit_s` is only a safety cap.
struct TabuSearchOptions {
  /// Seed of the run: tenures, tie-breaks and perturbations draw from
  /// Prng(Prng::DeriveSeed(seed, 2)).
  uint64_t seed = 1;
  /// Deterministic work limit: at most this many moves in all.
  int64_t max_iterations = int64_t{1} << 40;
  /// Stop after this many moves in a row without a better makespan than the best.
  int64_t max_stall = int64_t{1} << 40;
  /// A safety net in wall-clock seconds (0: none); a run that hits it depends on the
  /// machine's speed.
  double time_limit_s = 0.0;
  /// Stop as soon as the best makespan is at or below this value (0: never).
  Time target_makespan = 0;
};

/// The outcome of RunTabuSearch.
struct TabuSearchResult {
  /// The best schedule found: it satisfies every constraint of the model and its
  /// makespan is at most that of the initial schedule.
  Schedule schedule;
  /// Moves made.
  int64_t iterations = 0;
  /// The move after which the best schedule was found (0: the initial sequences).
  int64_t iteration_of_best = 0;
  /// Wall seconds from the call to the best schedule (reporting only).
  double seconds_to_best = 0.0;
};

/// Improves `initial` by tabu search over machine sequences (see the file comment).
/// The sequences are read from `initial` (each resource's activities in order of start,
/// then end, then id). Preconditions: IsSequencingModel(model), and `initial` has one
/// start per activity and satisfies every constraint (as ValidateSchedule checks); a
/// broken precondition fails a ROVERLOOP_CHECK, except that initial sequences whose
/// graph has a cycle (possible only with zero-length arcs between activities at the
/// same time) return `initial` unchanged.
TabuSearchResult RunTabuSearch(const Model& model, const Schedule& initial,
                               const TabuSearchOptions& options);

}  // namespace roverloop::core
