#pragma once
/// Readers for the public scheduling benchmark formats of shared/benchmarks (see its
/// README.md) and compilers from each instance into the core Model:
///
///  - the OR-Library job shop format (jsp/instances/*),
///  - the Brucker & Thiele job shop with sequence-dependent setup times (jsp_sdst/*.dat),
///  - the ProGen/max RCPSP/max format (rcpsp_max/*/*.sch).
///
/// Bad input never crashes: every reader returns a Status whose message is
/// `<name>:<line>: <what was expected>, found <what was there>`, with the 1-based line
/// of the file (for a truncated file, the line just past its end). Jobs and operations
/// are numbered from 0 in messages, as in the activity names ("j3.o2"); machines,
/// setup families and global operation numbers are quoted as the file writes them
/// (0-based machines in OR-Library files, 1-based everything in Brucker-Thiele files).
/// Every number in a file must be an integer of magnitude at most 10^12, and every
/// count (jobs, machines, activities, ...) at most 10^6.

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/status.h"

namespace roverloop::core {

/// One operation of a job: it runs on `machine` (0-based) for `duration` time units.
/// `setup_family` is the operation's 0-based setup family, -1 without setup times.
struct JobShopOperation {
  int machine = 0;
  Time duration = 0;
  int setup_family = -1;
};

/// A job shop: every job is a chain of operations, each on its own machine; a
/// machine runs one operation at a time. With setup times, between an operation of
/// family f and the next one of family g on the same machine at least
/// `setup_matrix[f][g]` time units pass, and an operation of family f starts no earlier
/// than `initial_setup[f]`.
struct JobShopInstance {
  std::string name;
  int num_machines = 0;
  std::vector<std::vector<JobShopOperation>> jobs;  // [job][operation]
  std::vector<std::vector<Time>> setup_matrix;      // [family][family], empty without setups
  std::vector<Time> initial_setup;                  // [family], may be empty
};

/// A generalised precedence of RCPSP/max, start to start: S(to) >= S(from) + lag. A
/// negative lag is a maximal time lag S(from) <= S(to) + |lag|.
struct RcpspMaxArc {
  int from = 0;
  int to = 0;
  Time lag = 0;
};

/// A single-mode RCPSP/max instance with renewable resources. Activities are numbered
/// as in the file: 0 is the source, n + 1 the sink, 1..n the real activities.
struct RcpspMaxInstance {
  std::string name;
  int num_resources = 0;
  std::vector<Time> durations;                // [activity], n + 2 entries
  std::vector<std::vector<int64_t>> demands;  // [activity][resource]
  std::vector<int64_t> capacities;            // [resource]
  std::vector<RcpspMaxArc> arcs;
};

/// Reads an OR-Library job shop file: lines starting with '#' are skipped; then
/// `n_jobs n_machines`; then one line per job with n_machines pairs `machine duration`
/// (machines 0-based, each visited exactly once, durations >= 0). The instance is named
/// after the file's base name without extension; errors quote `path`. A file that cannot
/// be opened gives "cannot open '<path>': <reason>".
StatusOr<JobShopInstance> ReadJobShop(const std::string& path);
/// As ReadJobShop(path), from `in`; `name` is the instance name and the file name in
/// error messages.
StatusOr<JobShopInstance> ReadJobShop(std::istream& in, const std::string& name);

/// Reads a Brucker & Thiele job shop with setup times (.dat): `n_machines n_jobs
/// n_families`; per job a line `n_ops` then n_ops triples `duration machine family`
/// (1-based); a line of the initial setup of each family; the n_families x n_families
/// setup matrix, one row per line; then per job a line with the successor list
/// `count succ...` of each of its operations (operations numbered 1.. across all jobs).
/// Errors: the successor lists are not exactly the chain of each job; the setup matrix
/// breaks the triangle inequality s[f][g] <= s[f][h] + s[h][g], or the initial setups
/// break s0[g] <= s0[f] + s[f][g] (the message names the families and the values);
/// negative times; a job that visits a machine twice; every malformed line.
StatusOr<JobShopInstance> ReadSetupJobShop(const std::string& path);
/// As ReadSetupJobShop(path), from `in`; `name` is the instance name and the file name
/// in error messages.
StatusOr<JobShopInstance> ReadSetupJobShop(std::istream& in, const std::string& name);

/// Reads a ProGen/max RCPSP/max file (.sch, LF or CRLF line endings): `n K 0 0`; n + 2
/// lines `activity mode n_succ succ... [lag]...`; n + 2 lines `activity mode duration
/// r_1..r_K`; a line of the K capacities. Activities must appear in order 0..n+1, in
/// mode 1; multi-mode files and non-renewable resources are errors.
StatusOr<RcpspMaxInstance> ReadRcpspMax(const std::string& path);
/// As ReadRcpspMax(path), from `in`; `name` is the instance name and the file name in
/// error messages.
StatusOr<RcpspMaxInstance> ReadRcpspMax(std::istream& in, const std::string& name);

/// The activity of operation `operation` of job `job` in MakeJobShopModel: the number of
/// operations of the jobs before `job`, plus `operation`. Precondition: both exist.
ActivityId JobShopActivity(const JobShopInstance& instance, int job, int operation);

/// Compiles a job shop into the core model: activity JobShopActivity(j, k) named
/// "j<j>.o<k>" with the operation's duration; end(o_k) <= start(o_k+1) in every job; one
/// UnaryResource "m<i>" per machine over its operations in job order. With setups
/// (non-empty setup_matrix) each machine gets setup_class = the operations' families,
/// the setup matrix and the initial setups. Precondition: `instance` is well formed
/// (as the readers return it); a broken one is a bug and fails a ROVERLOOP_CHECK.
Model MakeJobShopModel(const JobShopInstance& instance);

/// Compiles an RCPSP/max instance into the core model: activity i named "a<i>" for file
/// activity i (0..n+1); each arc as AddPrecedence(StartOf(from), StartOf(to), lag); one
/// CumulativeResource "r<k>" per resource with a ResourceUse over [start, end) of every
/// activity of positive demand (capacity 1 stays cumulative). Precondition: `instance`
/// is well formed (as ReadRcpspMax returns it), else a ROVERLOOP_CHECK fails.
Model MakeRcpspMaxModel(const RcpspMaxInstance& instance);

}  // namespace roverloop::core
