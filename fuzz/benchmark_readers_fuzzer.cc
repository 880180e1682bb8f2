// Fuzzes the benchmark readers, one target for all four formats: they share the line
// and number parsing, and a seed of one format is a good mutation start for another.
// The first byte picks the format ('j' job shop, 's' job shop with setup times,
// 'r' RCPSP/max, 'f' Bilge & Ulusoy FMS; any other byte modulo 4), the rest is the
// file's text. An FMS input is the job set, a NUL byte, then the layout. A file the
// reader accepts is compiled as `roverloop solve` would (the compilers' preconditions
// are what the readers promise). Bad input must come back as a Status with a message.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "core/benchmark_readers.h"
#include "core/check.h"
#include "core/fms_reader.h"
#include "core/robot_model.h"

using namespace roverloop;

namespace {

template <typename Instance>
void CheckError(const core::StatusOr<Instance>& result) {
  ROVERLOOP_CHECK(result.ok() || !result.status().message().empty());
}

void FuzzJobShop(const std::string& text, bool with_setups) {
  std::istringstream in(text);
  core::StatusOr<core::JobShopInstance> instance =
      with_setups ? core::ReadSetupJobShop(in, "fuzz.dat") : core::ReadJobShop(in, "fuzz");
  CheckError(instance);
  if (!instance.ok()) return;
  const core::Model model = core::MakeJobShopModel(*instance);
  ROVERLOOP_CHECK(model.unary_resources.size() == static_cast<size_t>(instance->num_machines));
}

void FuzzRcpspMax(const std::string& text) {
  std::istringstream in(text);
  core::StatusOr<core::RcpspMaxInstance> instance = core::ReadRcpspMax(in, "fuzz.sch");
  CheckError(instance);
  if (!instance.ok()) return;
  const core::Model model = core::MakeRcpspMaxModel(*instance);
  ROVERLOOP_CHECK(model.cumulative_resources.size() ==
                  static_cast<size_t>(instance->num_resources));
}

void FuzzFms(const std::string& text) {
  const size_t nul = text.find('\0');
  std::istringstream jobset(text.substr(0, nul));
  std::istringstream layout(nul == std::string::npos ? std::string() : text.substr(nul + 1));
  core::StatusOr<core::RobotProblem> problem =
      core::ReadBilgeUlusoy(jobset, "Jobset.txt", layout, "Layout.txt");
  CheckError(problem);
  if (!problem.ok()) return;
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*problem);
  CheckError(robot);
  if (robot.ok()) ROVERLOOP_CHECK(core::CalcRobotLowerBound(*problem, *robot) >= 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  constexpr std::string_view kTags = "jsrf";
  const size_t tag = kTags.find(static_cast<char>(data[0]));
  switch (tag != std::string_view::npos ? tag : data[0] % 4u) {
    case 0:
      FuzzJobShop(text, /*with_setups=*/false);
      break;
    case 1:
      FuzzJobShop(text, /*with_setups=*/true);
      break;
    case 2:
      FuzzRcpspMax(text);
      break;
    default:
      FuzzFms(text);
  }
  return 0;
}
