#pragma once
/// Scenarios the coordinator tests share.

#include "proto/scenario_generator.h"

namespace roverloop::coordinator {

/// The pinned 3-rover generated scenario (tests/coordinator/trace_hash_test.cc): 9 jobs
/// over 4 laboratories, seed 5.
inline proto::Scenario ThreeRovers() {
  proto::GeneratorOptions options;
  options.rovers = 3;
  options.jobs = 9;
  options.facilities = 4;
  options.seed = 5;
  return proto::MakeGeneratedScenario(options);
}

}  // namespace roverloop::coordinator
