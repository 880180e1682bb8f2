// Writes the binary seeds of the link fuzzers: one envelope of each kind (the Welcome
// carries scenarios/lab-single.textproto), serialized for envelope_fuzzer and framed for
// frame_decoder_fuzzer (see its input layout), plus a stream of all the frames cut into
// uneven pieces, and a header over the limit.
//   write_link_corpus fuzz/corpus
// The frames are built here by hand (a 4-byte big-endian length, then the envelope), as
// proto/link_frame.h specifies, so the seeds do not depend on its implementation.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "proto/link.pb.h"
#include "proto/scenario_loader.h"

using namespace roverloop;

namespace {

std::string Frame(const std::string& bytes) {
  const uint32_t n = static_cast<uint32_t>(bytes.size());
  std::string frame = {static_cast<char>(n >> 24), static_cast<char>((n >> 16) & 0xff),
                       static_cast<char>((n >> 8) & 0xff), static_cast<char>(n & 0xff)};
  return frame + bytes;
}

// frame_decoder_fuzzer's input: the limit bit, the piece sizes, the stream.
std::string DecoderInput(bool large_limit, const std::vector<uint8_t>& piece_sizes,
                         const std::string& stream) {
  std::string input = {static_cast<char>(large_limit ? 1 : 0),
                       static_cast<char>(piece_sizes.size())};
  for (uint8_t size : piece_sizes) input += static_cast<char>(size);
  return input + stream;
}

void Write(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

std::vector<std::pair<std::string, proto::Envelope>> Envelopes(const proto::Scenario& scenario) {
  std::vector<std::pair<std::string, proto::Envelope>> all;
  all.reserve(32);  // the pointers below stay valid while envelopes are added
  auto add = [&](const std::string& name) -> proto::Envelope& {
    return all.emplace_back(name, proto::Envelope()).second;
  };
  proto::Hello* hello = add("hello").mutable_hello();
  hello->set_protocol_version(1);
  hello->set_rover("robot");
  hello->set_token("secret");
  proto::Welcome* welcome = add("welcome").mutable_welcome();
  welcome->set_protocol_version(1);
  welcome->set_rover("robot");
  welcome->set_rover_index(0);
  *welcome->mutable_scenario() = scenario;
  welcome->mutable_setup()->set_seed(7);
  welcome->mutable_setup()->set_strategy(proto::RepairRecord::LOCAL);
  add("heartbeat").mutable_heartbeat();
  add("goodbye").mutable_goodbye()->set_reason("deadline missed");
  proto::PlanRequest* plan = add("plan_request").mutable_plan_request();
  plan->add_jobs("sample1");
  plan->add_jobs("sample2");
  proto::PlanReply* plan_reply = add("plan_reply").mutable_plan_reply();
  plan_reply->set_ok(true);
  plan_reply->set_makespan(9738);
  proto::PlannedActivity* planned = plan_reply->add_activities();
  planned->mutable_activity()->set_job("sample2");
  planned->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  planned->set_start(41);
  planned->set_end(49);
  auto add_jobs_to = [](proto::PlanRequest& request) {
    request.set_time(300);
    request.add_jobs("sample1");
  };
  proto::Observation* observation = add("observation").mutable_observation();
  observation->set_time(120);
  observation->set_rover("robot");
  observation->set_x(3.5);
  observation->set_y(-1.25);
  observation->set_battery_level(1400);
  observation->set_capacity_now(2);
  observation->set_at_site("intake");
  proto::AgentReply* reply = add("reply").mutable_reply();
  proto::Command* command = reply->add_commands();
  command->set_kind(proto::Command::START_MOVING);
  command->set_rover("robot");
  command->set_location("bench_spec");
  reply->set_next_start(130);
  add("report_request").mutable_report_request();
  proto::AgentReport* report = add("report").mutable_report();
  report->set_rover("robot");
  report->add_jobs("sample1");
  report->set_planned_makespan(9738);
  report->set_actual_makespan(9800);
  report->set_done(true);
  // The goal auction and the shared facilities (DESIGN.md, "Many rovers").
  proto::FacilityReservation reservation;
  reservation.set_facility("spectrometer");
  reservation.set_rover("other");
  reservation.set_job("sample3");
  reservation.set_operation(1);
  reservation.set_from(200);
  reservation.set_to(260);
  proto::BidRequest* bid_request = add("bid_request").mutable_bid_request();
  bid_request->add_jobs("sample1");
  bid_request->add_jobs("sample2");
  proto::PlanRequest* resume = add("bid_request_resume").mutable_bid_request()->mutable_resume();
  add_jobs_to(*resume);
  proto::BidReply* bid_reply = add("bid_reply").mutable_bid_reply();
  proto::Bid* bid = bid_reply->add_bids();
  bid->set_rover("robot");
  bid->set_job("sample1");
  bid->set_ok(true);
  bid->set_makespan(1800);
  bid->set_total_completion(1800);
  proto::Bid* refused = bid_reply->add_bids();
  refused->set_rover("robot");
  refused->set_job("sample9");
  refused->set_error("bid_request.jobs[1] = 'sample9': not a job of the scenario");
  add("award").mutable_award()->set_job("sample1");
  proto::Bid* committed = add("award_reply").mutable_award_reply()->mutable_committed();
  *committed = *bid;
  proto::PlanRequest* held = add("plan_request_reservations").mutable_plan_request();
  held->add_jobs("sample1");
  *held->add_reservations() = reservation;
  proto::PlannedActivity* hinted = held->add_hint();
  hinted->mutable_activity()->set_job("sample1");
  hinted->mutable_activity()->set_kind(proto::ActivityRef::LOAD);
  hinted->set_start(0);
  hinted->set_end(8);
  proto::Observation* retold = add("observation_reservations").mutable_observation();
  *retold = *observation;
  *retold->mutable_reservations()->add_reservations() = reservation;
  proto::AgentReply* republished = add("reply_reservations").mutable_reply();
  proto::FacilityReservation own = reservation;
  own.set_rover("robot");
  own.set_job("sample1");
  *republished->mutable_reservations()->add_reservations() = own;
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_link_corpus CORPUS_DIR (e.g. fuzz/corpus)\n");
    return 1;
  }
  core::StatusOr<proto::Scenario> scenario = proto::LoadScenarioFile(ROVERLOOP_LAB_SINGLE);
  if (!scenario.ok()) {
    std::fprintf(stderr, "%s\n", scenario.status().message().c_str());
    return 1;
  }
  const std::filesystem::path root = argv[1];
  std::string stream;
  std::string hello_frame;
  for (const auto& [name, envelope] : Envelopes(*scenario)) {
    const std::string bytes = envelope.SerializeAsString();
    Write(root / "envelope_fuzzer" / (name + ".pb"), bytes);
    Write(root / "frame_decoder_fuzzer" / (name + ".bin"), DecoderInput(true, {}, Frame(bytes)));
    if (envelope.has_hello()) hello_frame = Frame(bytes);
    stream += Frame(bytes);
  }
  Write(root / "frame_decoder_fuzzer" / "all_in_pieces.bin", DecoderInput(true, {0, 6, 99, 2}, stream));
  Write(root / "frame_decoder_fuzzer" / "handshake_byte_by_byte.bin",
        DecoderInput(false, {0}, hello_frame));
  Write(root / "frame_decoder_fuzzer" / "over_the_limit.bin",
        DecoderInput(false, {}, std::string(4, '\xff')));
  return 0;
}
