#include "coordinator/trace.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/unknown_field_set.h>
#include <google/protobuf/util/delimited_message_util.h>

#include "proto/event_validator.h"

namespace roverloop::coordinator {

void TraceHash::Add(const proto::TraceRecord& record) {
  hash_.Add(record.SerializeAsString());
}

std::string TraceHash::hex() const {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash_.value()));
  return buffer;
}

bool TraceWriter::Write(const proto::TraceRecord& record) {
  hash_.Add(record);
  ++num_records_;
  if (out_ == nullptr) return true;
  return google::protobuf::util::SerializeDelimitedToOstream(record, out_);
}

namespace {

// What a replay takes from the header and the event records, checked as `run` checks
// its flags and its event script.
core::Status ValidateReplayInput(const std::string& path, const std::vector<proto::TraceRecord>& records) {
  const proto::TraceHeader& header = records.front().header();
  if (header.step() < 1 || header.step() > kMaxStep) {
    return core::Status::Error(path + ": header.step = " + std::to_string(header.step()) +
                               ": must be in [1, " + std::to_string(kMaxStep) +
                               "] (time units), as run's --step; the trace is damaged or not from roverloop run");
  }
  if (header.strategy() != proto::RepairRecord::LOCAL && header.strategy() != proto::RepairRecord::GLOBAL) {
    return core::Status::Error(path + ": header.strategy = " + std::to_string(header.strategy()) +
                               ": must be LOCAL or GLOBAL; the trace is damaged or not from roverloop run");
  }
  proto::EventScript events;
  for (const proto::TraceRecord& record : records) {
    if (record.has_event()) *events.add_events() = record.event();
  }
  if (core::Status status = proto::ValidateEventScript(header.scenario(), events); !status.ok()) {
    return core::Status::Error(path + ": the trace's event records (events[k] is the k-th) are not valid for its "
                               "scenario:\n" + status.message());
  }
  return core::Status();
}

}  // namespace

core::StatusOr<std::vector<proto::TraceRecord>> ReadTraceFile(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return core::Status::Error("'" + path + "' is a directory, expected a trace file (trace.pb)");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return core::Status::Error("cannot open '" + path + "': " + std::strerror(errno != 0 ? errno : ENOENT));
  }
  google::protobuf::io::IstreamInputStream stream(&in);
  std::vector<proto::TraceRecord> records;
  while (true) {
    proto::TraceRecord record;
    bool clean_eof = false;
    const int64_t offset = stream.ByteCount();
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&record, &stream, &clean_eof)) {
      if (clean_eof) break;
      return core::Status::Error(path + ": record " + std::to_string(records.size()) +
                                 " at byte " + std::to_string(offset) +
                                 " does not parse: the trace is truncated or not a roverloop trace");
    }
    // Checked as they come, so an endless stream of zero bytes (empty records) stops at once.
    // A record of a kind this build does not know (a newer build's) is kept: it is not empty.
    if (record.record_case() == proto::TraceRecord::RECORD_NOT_SET &&
        record.GetReflection()->GetUnknownFields(record).empty()) {
      return core::Status::Error(path + ": record " + std::to_string(records.size()) + " at byte " +
                                 std::to_string(offset) + " is empty: not a roverloop trace");
    }
    if (records.empty() && !record.has_header()) {
      return core::Status::Error(path + ": a trace starts with a header record; this one does not");
    }
    records.push_back(std::move(record));
  }
  if (records.empty()) {
    return core::Status::Error(path + ": a trace starts with a header record; this one is empty");
  }
  if (core::Status status = ValidateReplayInput(path, records); !status.ok()) return status;
  return records;
}

std::string DescribeRecord(const proto::TraceRecord& record) {
  switch (record.record_case()) {
    case proto::TraceRecord::kHeader:
      return "header (scenario '" + record.header().scenario_name() + "')";
    case proto::TraceRecord::kCommand:
      return "command " + proto::Command::Kind_Name(record.command().kind()) + " to " +
             record.command().location() + " at t=" + std::to_string(record.command().time()) +
             " (rover " + record.command().rover() + ")";
    case proto::TraceRecord::kObservation:
      return "observation at t=" + std::to_string(record.observation().time()) + " (rover " +
             record.observation().rover() + ")";
    case proto::TraceRecord::kEvent:
      return "event at t=" + std::to_string(record.event().time());
    case proto::TraceRecord::kRepair:
      return "repair at t=" + std::to_string(record.repair().time()) + " (" + record.repair().cause() + ")";
    case proto::TraceRecord::kFooter:
      return "footer";
    case proto::TraceRecord::kPlan:
      return "plan at t=" + std::to_string(record.plan().time()) + " (rover " + record.plan().rover() + ")";
    case proto::TraceRecord::kLink:
      return "link " + proto::LinkEvent::Kind_Name(record.link().kind()) + " at cycle " +
             std::to_string(record.link().cycle()) + " (rover " + record.link().rover() + ")";
    case proto::TraceRecord::kAuction:
      return "auction round " + std::to_string(record.auction().round()) + " at t=" +
             std::to_string(record.auction().time()) + " (job " + record.auction().job() + " to rover " +
             record.auction().winner() + ")";
    case proto::TraceRecord::kDisabled:
      return "rover " + record.disabled().rover() + " disabled at t=" + std::to_string(record.disabled().time());
    case proto::TraceRecord::kReservations:
      return "reservations of rover " + record.reservations().rover() + " published again at t=" +
             std::to_string(record.reservations().time()) + " (" +
             std::to_string(record.reservations().collisions_size()) + " collisions)";
    case proto::TraceRecord::RECORD_NOT_SET:
      break;
  }
  return "empty record";
}

}  // namespace roverloop::coordinator
