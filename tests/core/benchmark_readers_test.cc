#include "core/benchmark_readers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace roverloop::core {
namespace {

namespace fs = std::filesystem;

// The shared benchmark folder, or "" when it is not there.
std::string BenchmarksDir() {
  const std::string dir = ROVERLOOP_BENCHMARKS_DIR;
  std::error_code error;
  return fs::is_directory(dir, error) ? dir : "";
}

#define SKIP_WITHOUT_BENCHMARKS(dir)                                                  \
  if ((dir).empty()) {                                                                \
    GTEST_SKIP() << "benchmark folder " << ROVERLOOP_BENCHMARKS_DIR << " is missing"; \
  }

// BEST_KNOWN.tsv: instance -> (n_jobs, n_machines).
std::map<std::string, std::pair<int, int>> ReadSizes(const std::string& tsv) {
  std::map<std::string, std::pair<int, int>> sizes;
  std::ifstream in(tsv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name;
    int jobs = 0;
    int machines = 0;
    fields >> name >> jobs >> machines;
    sizes[name] = {jobs, machines};
  }
  return sizes;
}

// The regular files of `dir` in name order.
std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

StatusOr<JobShopInstance> JobShopFrom(const std::string& text) {
  std::istringstream in(text);
  return ReadJobShop(in, "ft06");
}
StatusOr<JobShopInstance> SetupJobShopFrom(const std::string& text) {
  std::istringstream in(text);
  return ReadSetupJobShop(in, "t2.dat");
}
StatusOr<RcpspMaxInstance> RcpspMaxFrom(const std::string& text) {
  std::istringstream in(text);
  return ReadRcpspMax(in, "PSP1.SCH");
}

// ---------------------------------------------------------------------------------
// Job shop (OR-Library).

TEST(ReaderJobShop, ReadsFt06) {
  const std::string dir = BenchmarksDir();
  SKIP_WITHOUT_BENCHMARKS(dir);
  StatusOr<JobShopInstance> ft06 = ReadJobShop(dir + "/jsp/instances/ft06");
  ASSERT_TRUE(ft06.ok()) << ft06.status().message();
  EXPECT_EQ(ft06->name, "ft06");
  EXPECT_EQ(ft06->num_machines, 6);
  ASSERT_EQ(ft06->jobs.size(), 6u);
  for (const auto& job : ft06->jobs) EXPECT_EQ(job.size(), 6u);
  // "2  1  0  3  1  6  3  7  5  3  4  6" and "1  3  3  3  5  9  0 10  4  4  2  1".
  EXPECT_EQ(ft06->jobs[0][0].machine, 2);
  EXPECT_EQ(ft06->jobs[0][0].duration, 1);
  EXPECT_EQ(ft06->jobs[0][2].machine, 1);
  EXPECT_EQ(ft06->jobs[0][2].duration, 6);
  EXPECT_EQ(ft06->jobs[5][3].machine, 0);
  EXPECT_EQ(ft06->jobs[5][3].duration, 10);
  EXPECT_EQ(ft06->jobs[5][5].machine, 2);
  EXPECT_EQ(ft06->jobs[5][5].duration, 1);
  EXPECT_EQ(ft06->jobs[0][0].setup_family, -1);
  EXPECT_TRUE(ft06->setup_matrix.empty());
  Time total = 0;
  for (const auto& job : ft06->jobs) {
    for (const JobShopOperation& op : job) total += op.duration;
  }
  EXPECT_EQ(total, 197);
}

TEST(ReaderJobShop, ReadsEveryInstanceWithItsSize) {
  const std::string dir = BenchmarksDir();
  SKIP_WITHOUT_BENCHMARKS(dir);
  const auto sizes = ReadSizes(dir + "/jsp/BEST_KNOWN.tsv");
  const std::vector<fs::path> files = FilesIn(dir + "/jsp/instances");
  EXPECT_EQ(files.size(), 62u);
  for (const fs::path& file : files) {
    StatusOr<JobShopInstance> instance = ReadJobShop(file.string());
    ASSERT_TRUE(instance.ok()) << instance.status().message();
    ASSERT_EQ(sizes.count(instance->name), 1u) << instance->name;
    EXPECT_EQ(static_cast<int>(instance->jobs.size()), sizes.at(instance->name).first)
        << instance->name;
    EXPECT_EQ(instance->num_machines, sizes.at(instance->name).second) << instance->name;
  }
}

TEST(ReaderJobShop, SkipsCommentsAndBlankLines) {
  StatusOr<JobShopInstance> instance = JobShopFrom("# c\n\n2 2\n# mid\n0 1 1 2\r\n1 3 0 4\n\n");
  ASSERT_TRUE(instance.ok()) << instance.status().message();
  EXPECT_EQ(instance->name, "ft06");
  ASSERT_EQ(instance->jobs.size(), 2u);
  EXPECT_EQ(instance->jobs[1][1].machine, 0);
  EXPECT_EQ(instance->jobs[1][1].duration, 4);
}

TEST(ReaderJobShopErrors, CannotOpen) {
  StatusOr<JobShopInstance> instance = ReadJobShop("/nonexistent/x");
  EXPECT_EQ(instance.status().message(), "cannot open '/nonexistent/x': No such file or directory");
  StatusOr<RcpspMaxInstance> rcpsp = ReadRcpspMax("/nonexistent/x.sch");
  EXPECT_EQ(rcpsp.status().message(),
            "cannot open '/nonexistent/x.sch': No such file or directory");
}

TEST(ReaderJobShopErrors, CannotOpenDirectory) {
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_EQ(ReadSetupJobShop(dir).status().message(), "'" + dir + "' is a directory, expected a file");
}

TEST(ReaderJobShopErrors, ErrorsNameThePathGiven) {
  const fs::path file = fs::temp_directory_path() / "roverloop_reader_test_bad";
  {
    std::ofstream out(file);
    out << "1 1\n0 -5\n";
  }
  EXPECT_EQ(ReadJobShop(file.string()).status().message(),
            file.string() + ":2: job 0 operation 0 has negative duration -5");
  fs::remove(file);
}

TEST(ReaderJobShopErrors, WrongNumberOfPairs) {
  EXPECT_EQ(JobShopFrom("#\n#\n#\n#\n6 6\n"
                        "2 1 0 3 1 6 3 7 5 3 4 6\n"
                        "1 8 2 5 4 10 5 10 0 10 3\n")
                .status()
                .message(),
            "ft06:7: expected 12 numbers (6 machine/duration pairs), found 11");
}

TEST(ReaderJobShopErrors, WrongHeader) {
  EXPECT_EQ(JobShopFrom("6 6 1\n").status().message(),
            "ft06:1: expected 2 numbers (n_jobs n_machines), found 3");
}

TEST(ReaderJobShopErrors, CountOutOfRange) {
  EXPECT_EQ(JobShopFrom("0 6\n").status().message(), "ft06:1: n_jobs = 0: must be in [1, 1000000]");
  EXPECT_EQ(JobShopFrom("1 2000000\n").status().message(),
            "ft06:1: n_machines = 2000000: must be in [1, 1000000]");
}

TEST(ReaderJobShopErrors, MachineOutOfRange) {
  EXPECT_EQ(JobShopFrom("1 2\n0 5 7 1\n").status().message(),
            "ft06:2: job 0 operation 1: machine 7 out of range [0, 2)");
}

TEST(ReaderJobShopErrors, MachineVisitedTwice) {
  EXPECT_EQ(
      JobShopFrom("3 4\n0 1 1 1 2 1 3 1\n0 1 1 1 2 1 3 1\n3 1 2 1 3 1 0 1\n").status().message(),
      "ft06:4: job 2 visits machine 3 twice");
}

TEST(ReaderJobShopErrors, NegativeDuration) {
  EXPECT_EQ(JobShopFrom("1 2\n0 5 1 -4\n").status().message(),
            "ft06:2: job 0 operation 1 has negative duration -4");
}

TEST(ReaderJobShopErrors, NotAnInteger) {
  EXPECT_EQ(JobShopFrom("1 2\n0 5 1 4.5\n").status().message(),
            "ft06:2: expected an integer, found '4.5'");
  EXPECT_EQ(JobShopFrom("1 x\n").status().message(), "ft06:1: expected an integer, found 'x'");
}

TEST(ReaderJobShopErrors, IntegerTooLarge) {
  EXPECT_EQ(JobShopFrom("1 1\n0 99999999999999999999\n").status().message(),
            "ft06:2: integer 99999999999999999999 out of range [-1000000000000, 1000000000000]");
}

TEST(ReaderJobShopErrors, TruncatedFile) {
  EXPECT_EQ(JobShopFrom("# only\n3 1\n0 1\n").status().message(),
            "ft06:4: expected the line of job 1 (3 jobs), found end of file");
  EXPECT_EQ(JobShopFrom("# only comments\n").status().message(),
            "ft06:2: expected 'n_jobs n_machines', found end of file");
  EXPECT_EQ(JobShopFrom("").status().message(),
            "ft06:1: expected 'n_jobs n_machines', found end of file");
}

TEST(ReaderJobShopErrors, TrailingContent) {
  EXPECT_EQ(JobShopFrom("1 1\n0 1\n\n0 1\n").status().message(),
            "ft06:4: expected end of file after 1 jobs, found '0'");
}

// ---------------------------------------------------------------------------------
// Job shop with setup times (Brucker & Thiele).

// Two machines, two jobs of two operations, two families; line numbers in comments.
std::string SmallSetupFile(const std::string& initial = "3 4",
                           const std::string& matrix = "0 2\n5 0",
                           const std::string& successors = "1 2 0\n1 4 0") {
  return "2 2 2\n"             // 1
         "2 7 1 1 8 2 1\n"     // 2: job 0: (7 on m1, f1) then (8 on m2, f1)
         "2 9 2 2 6 1 2\n"     // 3: job 1: (9 on m2, f2) then (6 on m1, f2)
         + initial + "\n"      // 4
         + matrix + "\n"       // 5, 6
         + successors + "\n";  // 7, 8
}

TEST(ReaderSetupJobShop, ReadsSmallFile) {
  StatusOr<JobShopInstance> instance = SetupJobShopFrom(SmallSetupFile());
  ASSERT_TRUE(instance.ok()) << instance.status().message();
  EXPECT_EQ(instance->num_machines, 2);
  ASSERT_EQ(instance->jobs.size(), 2u);
  EXPECT_EQ(instance->jobs[1][0].duration, 9);
  EXPECT_EQ(instance->jobs[1][0].machine, 1);
  EXPECT_EQ(instance->jobs[1][0].setup_family, 1);
  EXPECT_EQ(instance->initial_setup, (std::vector<Time>{3, 4}));
  EXPECT_EQ(instance->setup_matrix, (std::vector<std::vector<Time>>{{0, 2}, {5, 0}}));
}

TEST(ReaderSetupJobShop, ReadsT2Ps05) {
  const std::string dir = BenchmarksDir();
  SKIP_WITHOUT_BENCHMARKS(dir);
  for (const fs::path& file : FilesIn(dir + "/jsp_sdst")) {
    if (file.extension() != ".dat") continue;
    StatusOr<JobShopInstance> instance = ReadSetupJobShop(file.string());
    EXPECT_TRUE(instance.ok()) << instance.status().message();
  }
  StatusOr<JobShopInstance> t2 = ReadSetupJobShop(dir + "/jsp_sdst/t2-ps05.dat");
  ASSERT_TRUE(t2.ok()) << t2.status().message();
  EXPECT_EQ(t2->name, "t2-ps05");
  EXPECT_EQ(t2->num_machines, 5);
  ASSERT_EQ(t2->jobs.size(), 10u);
  // Job 1 (second line): "5 5 5 2 35 4 2 ...": duration 5 on machine 5, family 2.
  EXPECT_EQ(t2->jobs[1][0].duration, 5);
  EXPECT_EQ(t2->jobs[1][0].machine, 4);
  EXPECT_EQ(t2->jobs[1][0].setup_family, 1);
  EXPECT_EQ(t2->jobs[0][0].duration, 72);
  EXPECT_EQ(t2->jobs[0][0].machine, 1);
  // Jobs j and j + 5 share family j.
  for (int j = 0; j < 5; ++j) {
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(t2->jobs[j][k].setup_family, j);
      EXPECT_EQ(t2->jobs[j + 5][k].setup_family, j);
    }
  }
  EXPECT_EQ(t2->initial_setup, (std::vector<Time>{10, 20, 30, 40, 50}));
  ASSERT_EQ(t2->setup_matrix.size(), 5u);
  EXPECT_EQ(t2->setup_matrix[1], (std::vector<Time>{40, 0, 10, 20, 30}));
}

TEST(ReaderSetupJobShopErrors, TriangleInequality) {
  const std::string three = "2 2 3\n1 7 1 1\n1 9 2 3\n";
  EXPECT_EQ(SetupJobShopFrom(three + "0 0 0\n0 1 9\n1 0 1\n1 1 0\n0\n0\n").status().message(),
            "t2.dat:5: setup times violate the triangle inequality: s[1][3] = 9 > s[1][2] + "
            "s[2][3] = 1 + 1");
}

TEST(ReaderSetupJobShopErrors, InitialSetupTriangleInequality) {
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 9")).status().message(),
            "t2.dat:4: initial setups violate the triangle inequality: s0[2] = 9 > s0[1] + "
            "s[1][2] = 3 + 2");
}

TEST(ReaderSetupJobShopErrors, SuccessorsNotTheJobChain) {
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n5 0", "1 2 0\n1 3 0")).status().message(),
            "t2.dat:8: operation 3 (job 1, operation 0) has successors [3], expected [4] (the "
            "chain of job 1)");
  EXPECT_EQ(
      SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n5 0", "1 2 1 3\n1 4 0")).status().message(),
      "t2.dat:7: operation 2 (job 0, operation 1) has successors [3], expected [] (the "
      "chain of job 0)");
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n5 0", "1 2 0\n1 4")).status().message(),
            "t2.dat:8: expected the successor list of operation 4 (job 1, operation 1), found "
            "end of line");
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n5 0", "3 2 0\n1 4 0")).status().message(),
            "t2.dat:7: expected 3 successors of operation 1 (job 0, operation 0), found 2 "
            "numbers");
  EXPECT_EQ(
      SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n5 0", "1 2 0 7\n1 4 0")).status().message(),
      "t2.dat:7: expected end of line after the successor lists of job 0, found '7'");
}

TEST(ReaderSetupJobShopErrors, WrongNumberOfTriples) {
  EXPECT_EQ(SetupJobShopFrom("2 1 1\n2 7 1 1 8 2\n").status().message(),
            "t2.dat:2: expected 7 numbers (n_ops = 2, then 2 duration/machine/family triples), "
            "found 6");
}

TEST(ReaderSetupJobShopErrors, MachineAndFamilyOutOfRange) {
  EXPECT_EQ(SetupJobShopFrom("2 1 1\n2 7 1 1 8 3 1\n").status().message(),
            "t2.dat:2: job 0 operation 1: machine 3 out of range [1, 2]");
  EXPECT_EQ(SetupJobShopFrom("2 1 1\n2 7 1 1 8 2 2\n").status().message(),
            "t2.dat:2: job 0 operation 1: family 2 out of range [1, 1]");
  EXPECT_EQ(SetupJobShopFrom("2 1 1\n2 7 1 1 8 1 1\n").status().message(),
            "t2.dat:2: job 0 visits machine 1 twice");
  EXPECT_EQ(SetupJobShopFrom("2 1 1\n3 7 1 1 8 1 1 1 1 1\n").status().message(),
            "t2.dat:2: job 0 n_ops = 3: must be in [1, 2]");
}

TEST(ReaderSetupJobShopErrors, NegativeTimes) {
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 -4")).status().message(),
            "t2.dat:4: initial setup of family 2 is negative: -4");
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n-5 0")).status().message(),
            "t2.dat:6: setup time from family 2 to family 1 is negative: -5");
}

TEST(ReaderSetupJobShopErrors, TruncatedFile) {
  EXPECT_EQ(SetupJobShopFrom("2 2 2\n2 7 1 1 8 2 1\n2 9 2 2 6 1 2\n3 4\n0 2\n").status().message(),
            "t2.dat:6: expected row 2 of the setup matrix, found end of file");
  EXPECT_EQ(SetupJobShopFrom(SmallSetupFile("3 4", "0 2\n5 0", "1 2 0")).status().message(),
            "t2.dat:8: expected the successor lists of job 1, found end of file");
}

// ---------------------------------------------------------------------------------
// RCPSP/max (ProGen/max).

// Two real activities, one resource; CRLF line endings as in the real files.
std::string SmallSchFile(const std::string& activity_1 = "1\t1\t2\t2\t3\t[2]\t[1]") {
  return "2\t1\t0\t0\r\n"               // 1
         "0\t1\t2\t1\t2\t[0]\t[0]\r\n"  // 2
         + activity_1 +
         "\r\n"                          // 3
         "2\t1\t2\t1\t3\t[-4]\t[1]\r\n"  // 4
         "3\t1\t0\r\n"                   // 5
         "0\t1\t0\t0\r\n"                // 6
         "1\t1\t2\t1\r\n"                // 7
         "2\t1\t1\t2\r\n"                // 8
         "3\t1\t0\t0\r\n"                // 9
         "2\r\n";                        // 10
}

TEST(ReaderRcpspMax, ReadsSmallFile) {
  StatusOr<RcpspMaxInstance> instance = RcpspMaxFrom(SmallSchFile());
  ASSERT_TRUE(instance.ok()) << instance.status().message();
  EXPECT_EQ(instance->num_resources, 1);
  EXPECT_EQ(instance->durations, (std::vector<Time>{0, 2, 1, 0}));
  EXPECT_EQ(instance->demands, (std::vector<std::vector<int64_t>>{{0}, {1}, {2}, {0}}));
  EXPECT_EQ(instance->capacities, (std::vector<int64_t>{2}));
  ASSERT_EQ(instance->arcs.size(), 6u);
  EXPECT_EQ(instance->arcs[4].from, 2);
  EXPECT_EQ(instance->arcs[4].to, 1);
  EXPECT_EQ(instance->arcs[4].lag, -4);
}

TEST(ReaderRcpspMax, ReadsPsp1) {
  const std::string dir = BenchmarksDir();
  SKIP_WITHOUT_BENCHMARKS(dir);
  StatusOr<RcpspMaxInstance> psp1 = ReadRcpspMax(dir + "/rcpsp_max/j10/PSP1.SCH");
  ASSERT_TRUE(psp1.ok()) << psp1.status().message();
  EXPECT_EQ(psp1->name, "PSP1");
  EXPECT_EQ(psp1->num_resources, 5);
  ASSERT_EQ(psp1->durations.size(), 12u);
  EXPECT_EQ(psp1->durations[2], 10);
  EXPECT_EQ(psp1->demands[3], (std::vector<int64_t>{4, 0, 2, 2, 3}));
  EXPECT_EQ(psp1->capacities, (std::vector<int64_t>(5, 5)));
  // "8  1  3  1  2  11  [-22]  [-34]  [2]": two maximal time lags.
  std::vector<std::pair<int, Time>> from_8;
  for (const RcpspMaxArc& arc : psp1->arcs) {
    if (arc.from == 8) from_8.emplace_back(arc.to, arc.lag);
  }
  EXPECT_EQ(from_8, (std::vector<std::pair<int, Time>>{{1, -22}, {2, -34}, {11, 2}}));
}

TEST(ReaderRcpspMax, ReadsEveryInstanceWithItsSize) {
  const std::string dir = BenchmarksDir();
  SKIP_WITHOUT_BENCHMARKS(dir);
  const auto sizes = ReadSizes(dir + "/rcpsp_max/BEST_KNOWN.tsv");
  int count = 0;
  for (const std::string set : {"j10", "j20", "ubo10", "ubo20"}) {
    for (const fs::path& file : FilesIn(dir + "/rcpsp_max/" + set)) {
      if (file.extension() != ".SCH" && file.extension() != ".sch") continue;
      ++count;
      StatusOr<RcpspMaxInstance> instance = ReadRcpspMax(file.string());
      ASSERT_TRUE(instance.ok()) << instance.status().message();
      const std::string key = set + "/" + file.filename().string();
      ASSERT_EQ(sizes.count(key), 1u) << key;
      EXPECT_EQ(static_cast<int>(instance->durations.size()), sizes.at(key).first + 2) << key;
      EXPECT_EQ(instance->num_resources, sizes.at(key).second) << key;
    }
  }
  EXPECT_EQ(count, 720);
}

TEST(ReaderRcpspMaxErrors, SuccessorsAndLagsDiffer) {
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("1\t1\t3\t2\t3\t1\t[2]\t[1]")).status().message(),
            "PSP1.SCH:3: activity 1 lists 3 successors but 2 lags");
}

TEST(ReaderRcpspMaxErrors, DeclaredSuccessorsDiffer) {
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("1\t1\t3\t2\t3\t[2]\t[1]")).status().message(),
            "PSP1.SCH:3: activity 1 declares 3 successors but lists 2");
}

TEST(ReaderRcpspMaxErrors, SuccessorOutOfRange) {
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("1\t1\t2\t2\t4\t[2]\t[1]")).status().message(),
            "PSP1.SCH:3: activity 1: successor 4 out of range [0, 3]");
}

TEST(ReaderRcpspMaxErrors, BadLag) {
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("1\t1\t2\t2\t3\t[2]\t1")).status().message(),
            "PSP1.SCH:3: expected a lag in brackets like '[5]', found '1'");
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("1\t1\t2\t2\t3\t[2]\t[x]")).status().message(),
            "PSP1.SCH:3: expected an integer, found 'x'");
}

TEST(ReaderRcpspMaxErrors, ActivitiesOutOfOrder) {
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("5\t1\t0")).status().message(),
            "PSP1.SCH:3: expected activity 1, found activity 5");
}

TEST(ReaderRcpspMaxErrors, MultiMode) {
  EXPECT_EQ(RcpspMaxFrom(SmallSchFile("1\t2\t0")).status().message(),
            "PSP1.SCH:3: activity 1 has mode 2: only single-mode instances (mode 1) are "
            "supported");
}

TEST(ReaderRcpspMaxErrors, NonRenewableResources) {
  EXPECT_EQ(RcpspMaxFrom("2\t1\t1\t0\r\n").status().message(),
            "PSP1.SCH:1: only renewable resources are supported: expected 0 0 non-renewable and "
            "doubly constrained resources, found 1 0");
}

TEST(ReaderRcpspMaxErrors, WrongNumberOfDemands) {
  std::string text = SmallSchFile();
  text.replace(text.find("2\t1\t1\t2\r\n"), 9, "2\t1\t1\r\n");
  EXPECT_EQ(RcpspMaxFrom(text).status().message(),
            "PSP1.SCH:8: expected 4 numbers (activity, mode, duration and 1 demands), found 3");
}

TEST(ReaderRcpspMaxErrors, NegativeDurationDemandCapacity) {
  std::string text = SmallSchFile();
  text.replace(text.find("2\t1\t1\t2\r\n"), 9, "2\t1\t-1\t2\r\n");
  EXPECT_EQ(RcpspMaxFrom(text).status().message(),
            "PSP1.SCH:8: activity 2 has negative duration -1");
  text = SmallSchFile();
  text.replace(text.find("2\t1\t1\t2\r\n"), 9, "2\t1\t1\t-2\r\n");
  EXPECT_EQ(RcpspMaxFrom(text).status().message(),
            "PSP1.SCH:8: activity 2 has negative demand -2 of resource 0");
  text = SmallSchFile();
  text.replace(text.rfind("2\r\n"), 3, "-2\r\n");
  EXPECT_EQ(RcpspMaxFrom(text).status().message(),
            "PSP1.SCH:10: capacity of resource 0 is negative: -2");
}

TEST(ReaderRcpspMaxErrors, TruncatedFile) {
  std::string text = SmallSchFile();
  text.resize(text.rfind("2\r\n"));
  EXPECT_EQ(RcpspMaxFrom(text).status().message(),
            "PSP1.SCH:10: expected the capacity of each resource, found end of file");
  EXPECT_EQ(RcpspMaxFrom("2\t1\t0\t0\r\n0\t1\t0\r\n").status().message(),
            "PSP1.SCH:3: expected the successors of activity 1, found end of file");
}

// ---------------------------------------------------------------------------------
// Compilers into the core model.

TEST(ReaderModel, JobShopModel) {
  StatusOr<JobShopInstance> instance = JobShopFrom("2 3\n0 1 1 2 2 3\n2 4 0 5 1 6\n");
  ASSERT_TRUE(instance.ok()) << instance.status().message();
  const Model model = MakeJobShopModel(*instance);
  EXPECT_EQ(model.name, "ft06");
  ASSERT_EQ(model.activities.size(), 6u);
  EXPECT_EQ(JobShopActivity(*instance, 1, 2), 5);
  EXPECT_EQ(model.activities[5].name, "j1.o2");
  EXPECT_EQ(model.activities[5].duration, 6);
  ASSERT_EQ(model.constraints.size(), 4u);
  EXPECT_EQ(model.constraints[2].from, EndOf(3));
  EXPECT_EQ(model.constraints[2].to, StartOf(4));
  EXPECT_EQ(model.constraints[2].lo, 0);
  EXPECT_EQ(model.constraints[2].hi, kNoBound);
  ASSERT_EQ(model.unary_resources.size(), 3u);
  EXPECT_EQ(model.unary_resources[0].name, "m0");
  EXPECT_EQ(model.unary_resources[0].activities, (std::vector<ActivityId>{0, 4}));
  EXPECT_EQ(model.unary_resources[2].activities, (std::vector<ActivityId>{2, 3}));
  EXPECT_FALSE(model.unary_resources[0].has_setups());
  EXPECT_TRUE(model.cumulative_resources.empty());
}

TEST(ReaderModel, SetupJobShopModel) {
  StatusOr<JobShopInstance> instance = SetupJobShopFrom(SmallSetupFile());
  ASSERT_TRUE(instance.ok()) << instance.status().message();
  const Model model = MakeJobShopModel(*instance);
  ASSERT_EQ(model.unary_resources.size(), 2u);
  const UnaryResource& m0 = model.unary_resources[0];
  EXPECT_EQ(m0.activities, (std::vector<ActivityId>{0, 3}));
  EXPECT_EQ(m0.setup_class, (std::vector<int>{0, 1}));
  EXPECT_EQ(m0.setup_matrix, instance->setup_matrix);
  EXPECT_EQ(m0.initial_setup, (std::vector<Time>{3, 4}));
}

TEST(ReaderModel, RcpspMaxModel) {
  StatusOr<RcpspMaxInstance> instance = RcpspMaxFrom(SmallSchFile());
  ASSERT_TRUE(instance.ok()) << instance.status().message();
  const Model model = MakeRcpspMaxModel(*instance);
  ASSERT_EQ(model.activities.size(), 4u);
  EXPECT_EQ(model.activities[2].name, "a2");
  EXPECT_EQ(model.activities[1].duration, 2);
  ASSERT_EQ(model.constraints.size(), 6u);
  EXPECT_EQ(model.constraints[4].from, StartOf(2));
  EXPECT_EQ(model.constraints[4].to, StartOf(1));
  EXPECT_EQ(model.constraints[4].lo, -4);
  EXPECT_EQ(model.constraints[4].hi, kNoBound);
  ASSERT_EQ(model.cumulative_resources.size(), 1u);
  const CumulativeResource& r0 = model.cumulative_resources[0];
  EXPECT_EQ(r0.name, "r0");
  EXPECT_EQ(r0.capacity, 2);
  ASSERT_EQ(r0.uses.size(), 2u);  // source and sink demand nothing
  EXPECT_EQ(r0.uses[1].from, StartOf(2));
  EXPECT_EQ(r0.uses[1].to, EndOf(2));
  EXPECT_EQ(r0.uses[1].amount, 2);
  EXPECT_TRUE(model.unary_resources.empty());
}

}  // namespace
}  // namespace roverloop::core
