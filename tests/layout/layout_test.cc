// Keeps the folder boundaries of DESIGN.md by reading the #include lines of every source
// file: core includes nothing of ours outside core/ and no protobuf, Box2D or Asio header;
// world and agents never include each other; Box2D stays in world/'s .cc files (STYLE.md);
// only cli/ includes coordinator/ and nothing includes cli/.

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

namespace roverloop {
namespace {

namespace fs = std::filesystem;

// One #include line of a source file.
struct IncludeLine {
  std::string file;    // relative to the source root, e.g. "core/esta.cc"
  int line = 0;        // 1-based
  std::string header;  // what is between the quotes or the angle brackets
  bool angled = false;
};

std::string_view TopFolder(std::string_view path) { return path.substr(0, path.find('/')); }

bool StartsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// Our folders: a quoted include that starts with one of these names one of our files.
constexpr std::string_view kOurFolders[] = {"core", "proto", "world", "agents", "coordinator", "cli"};

bool IsOurs(std::string_view header) {
  for (std::string_view folder : kOurFolders) {
    if (TopFolder(header) == folder && header.size() > folder.size()) return true;
  }
  return false;
}

bool IsProtobuf(const IncludeLine& include) {
  return StartsWith(include.header, "google/protobuf/") || EndsWith(include.header, ".pb.h");
}
bool IsBox2d(const IncludeLine& include) { return StartsWith(include.header, "box2d/"); }
bool IsAsio(const IncludeLine& include) {
  return StartsWith(include.header, "boost/asio") || StartsWith(include.header, "asio");
}

// Why `include` breaks a folder boundary, or "" when it is allowed.
std::string CalcViolation(const IncludeLine& include) {
  const std::string_view from = TopFolder(include.file);
  const std::string_view to = include.angled ? std::string_view() : TopFolder(include.header);
  if (from == "core") {
    if (IsProtobuf(include)) return "core includes no protobuf header";
    if (IsBox2d(include)) return "core includes no Box2D header";
    if (IsAsio(include)) return "core includes no Asio header";
    if (!include.angled && to != "core") return "core includes nothing of ours outside core/";
  }
  if (IsBox2d(include) && (from != "world" || !EndsWith(include.file, ".cc"))) {
    return "Box2D is included only by world/'s .cc files (no Box2D type in a public header)";
  }
  if (include.angled) return "";
  if (from == "world" && to == "agents") return "world never includes agents/";
  if (from == "agents" && to == "world") return "agents never include world/ (they see it through messages)";
  if (to == "coordinator" && from != "coordinator" && from != "cli") {
    return "only the coordinator and the command line include coordinator/";
  }
  if (to == "cli" && from != "cli") return "nothing outside cli/ includes cli/";
  return "";
}

IncludeLine Include(std::string file, std::string header, bool angled = false) {
  return {std::move(file), 1, std::move(header), angled};
}

// The #include lines of one file; `relative` is its path from the source root.
std::vector<IncludeLine> ReadIncludes(const fs::path& path, const std::string& relative) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<IncludeLine> includes;
  std::ifstream in(path);
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::smatch match;
    if (std::regex_search(text, match, kInclude)) {
      includes.push_back({relative, line, match[2].str(), match[1].str() == "<"});
    }
  }
  return includes;
}

bool IsSource(const fs::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".h" || ext == ".cc" || ext == ".hpp" || ext == ".cpp" || ext == ".inc";
}

TEST(LayoutRules, CoreIncludesOnlyCoreAndTheStandardLibrary) {
  EXPECT_EQ(CalcViolation(Include("core/esta.cc", "core/model.h")), "");
  EXPECT_EQ(CalcViolation(Include("core/esta.cc", "vector", true)), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "proto/scenario_loader.h")), "");
  EXPECT_NE(CalcViolation(Include("core/esta.h", "world/world.h")), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "agents/dispatcher.h")), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "proto/scenario.pb.h")), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "google/protobuf/message.h", true)), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "box2d/box2d.h", true)), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "boost/asio.hpp", true)), "");
  EXPECT_NE(CalcViolation(Include("core/esta.cc", "boost/asio/strand.hpp", true)), "");
}

TEST(LayoutRules, WorldAndAgentsNeverIncludeEachOther) {
  EXPECT_EQ(CalcViolation(Include("world/world.cc", "core/model.h")), "");
  EXPECT_EQ(CalcViolation(Include("world/world.cc", "proto/scenario.pb.h")), "");
  EXPECT_EQ(CalcViolation(Include("agents/dispatcher.cc", "proto/spa.pb.h")), "");
  EXPECT_NE(CalcViolation(Include("world/world.cc", "agents/dispatcher.h")), "");
  EXPECT_NE(CalcViolation(Include("agents/rover_agent.h", "world/world_state.h")), "");
}

TEST(LayoutRules, Box2dStaysInWorldsSourceFiles) {
  EXPECT_EQ(CalcViolation(Include("world/drive_physics.cc", "box2d/box2d.h", true)), "");
  EXPECT_NE(CalcViolation(Include("world/drive_physics.h", "box2d/box2d.h", true)), "");
  EXPECT_NE(CalcViolation(Include("coordinator/simulation.cc", "box2d/box2d.h", true)), "");
}

TEST(LayoutRules, CoordinatorAndCliAreIncludedOnlyFromAbove) {
  EXPECT_EQ(CalcViolation(Include("cli/run_command.cc", "coordinator/simulation.h")), "");
  EXPECT_EQ(CalcViolation(Include("coordinator/simulation.cc", "world/world.h")), "");
  EXPECT_EQ(CalcViolation(Include("coordinator/simulation.cc", "agents/rover_agent.h")), "");
  EXPECT_NE(CalcViolation(Include("agents/agent_client.cc", "coordinator/agent_link.h")), "");
  EXPECT_NE(CalcViolation(Include("world/world.cc", "coordinator/trace.h")), "");
  EXPECT_NE(CalcViolation(Include("coordinator/simulation.cc", "cli/gantt_svg.h")), "");
}

TEST(LayoutRules, ReadsIncludeLinesWithSpacesAndComments) {
  const fs::path path = fs::path(testing::TempDir()) / "layout_test_sample.cc";
  {
    std::ofstream out(path);
    out << "// #include \"not/an/include.h\"\n"
        << "#include \"core/model.h\"  // why\n"
        << "  #  include <vector>\n"
        << "int x;\n";
  }
  const std::vector<IncludeLine> includes = ReadIncludes(path, "core/sample.cc");
  ASSERT_EQ(includes.size(), 2u);
  EXPECT_EQ(includes[0].header, "core/model.h");
  EXPECT_EQ(includes[0].line, 2);
  EXPECT_FALSE(includes[0].angled);
  EXPECT_EQ(includes[1].header, "vector");
  EXPECT_TRUE(includes[1].angled);
  fs::remove(path);
}

// Every source file of every folder of ours keeps the rules above.
TEST(Layout, EverySourceFileKeepsTheFolderBoundaries) {
  const fs::path root = ROVERLOOP_SOURCE_DIR;
  size_t files = 0;
  size_t ours = 0;
  for (std::string_view folder : kOurFolders) {
    ASSERT_TRUE(fs::is_directory(root / folder)) << (root / folder);
    const size_t files_before = files;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root / folder)) {
      if (!entry.is_regular_file() || !IsSource(entry.path())) continue;
      ++files;
      const std::string relative = fs::relative(entry.path(), root).generic_string();
      for (const IncludeLine& include : ReadIncludes(entry.path(), relative)) {
        if (!include.angled && IsOurs(include.header)) ++ours;
        const std::string why = CalcViolation(include);
        EXPECT_EQ(why, "") << include.file << ":" << include.line << ": #include "
                           << (include.angled ? "<" : "\"") << include.header
                           << (include.angled ? ">" : "\"") << ": " << why;
      }
    }
    EXPECT_GT(files, files_before) << "no source file in " << folder << "/";
  }
  // The scan really read the tree (a wrong root would pass vacuously).
  EXPECT_GT(files, 50u);
  EXPECT_GT(ours, 100u) << files << " files, " << ours << " includes of ours";
}

}  // namespace
}  // namespace roverloop
