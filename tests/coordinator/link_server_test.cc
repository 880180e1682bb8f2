#include "coordinator/link_server.h"

#include <gtest/gtest.h>
#include <poll.h>

#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "agents/agent_client.h"
#include "proto/link_frame.h"

namespace roverloop::coordinator {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

// Outer bound of every wait: generous, so that a loaded machine only makes tests slower.
constexpr milliseconds kPatience{20000};

// Waits for `condition` to hold, polling it; false when kPatience passed first.
bool WaitFor(const std::function<bool()>& condition) {
  const auto give_up = Clock::now() + kPatience;
  while (!condition()) {
    if (Clock::now() > give_up) return false;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return true;
}

proto::Welcome MakeWelcome(int rover) {
  proto::Welcome welcome;
  welcome.mutable_scenario()->set_name("link-test");
  welcome.mutable_setup()->set_seed(static_cast<uint64_t>(100 + rover));
  return welcome;
}

// An agent that answers each request at once; its answers carry the request's time.
proto::Envelope Echo(const proto::Envelope& request) {
  proto::Envelope answer;
  switch (request.body_case()) {
    case proto::Envelope::kPlanRequest:
      answer.mutable_plan_reply()->set_ok(true);
      answer.mutable_plan_reply()->set_makespan(request.plan_request().time() + 10);
      break;
    case proto::Envelope::kObservation: {
      proto::Command* command = answer.mutable_reply()->add_commands();
      command->set_kind(proto::Command::START_MOVING);
      command->set_rover(request.observation().rover());
      command->set_time(request.observation().time());
      break;
    }
    case proto::Envelope::kReportRequest:
      answer.mutable_report()->set_done(true);
      break;
    default:
      answer.mutable_goodbye()->set_reason("not a request");
  }
  return answer;
}

proto::Envelope MakeObservation(const std::string& rover, int64_t time) {
  proto::Envelope envelope;
  envelope.mutable_observation()->set_rover(rover);
  envelope.mutable_observation()->set_time(time);
  return envelope;
}

// Rover `rover`'s link answers observations, each with its own time.
void ExpectServes(AgentLink& link, const std::string& rover) {
  for (int64_t time = 1; time <= 3; ++time) {
    link.Send(MakeObservation(rover, time));
    const core::StatusOr<proto::Envelope> answer = link.Receive();
    ASSERT_TRUE(answer.ok()) << answer.status().message();
    ASSERT_TRUE(answer->has_reply());
    ASSERT_EQ(answer->reply().commands_size(), 1);
    EXPECT_EQ(answer->reply().commands(0).time(), time);
    EXPECT_EQ(answer->reply().commands(0).rover(), rover);
  }
}

// RunAgentClient on its own thread, with one handler for every session.
class AgentThread {
 public:
  AgentThread(agents::AgentClientOptions options, agents::EnvelopeHandler handler)
      : thread_([this, options, handler] {
          status_ = agents::RunAgentClient(
              options, [this, handler](const proto::Welcome& welcome)
                           -> core::StatusOr<agents::EnvelopeHandler> {
                std::lock_guard<std::mutex> lock(mutex_);
                welcome_ = welcome;
                return handler;
              });
          done_ = true;
        }) {}
  ~AgentThread() {
    if (thread_.joinable()) thread_.join();
  }
  core::Status Join() {
    thread_.join();
    return status_;
  }
  bool done() const { return done_; }
  proto::Welcome welcome() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return welcome_;
  }

 private:
  mutable std::mutex mutex_;
  proto::Welcome welcome_;
  core::Status status_;
  std::atomic<bool> done_{false};
  std::thread thread_;  // last: it starts once the rest is built
};

// A hand-driven peer on a blocking socket: it sends exactly the bytes a test says.
class RawPeer {
 public:
  explicit RawPeer(uint16_t port) : socket_(io_) {
    socket_.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  }
  // How the server names this peer: "address:port".
  std::string name() const {
    return "127.0.0.1:" + std::to_string(socket_.local_endpoint().port());
  }
  void Write(const std::string& bytes) { asio::write(socket_, asio::buffer(bytes)); }
  void SendHello(const std::string& rover, uint32_t version = proto::kLinkProtocolVersion,
                 const std::string& token = "") {
    proto::Envelope hello;
    hello.mutable_hello()->set_protocol_version(version);
    hello.mutable_hello()->set_rover(rover);
    hello.mutable_hello()->set_token(token);
    Write(proto::EncodeFrame(hello));
  }
  // The next frame that is not a heartbeat; nullopt at the end of the stream or after
  // kPatience.
  std::optional<proto::Envelope> ReadFrame() {
    const auto give_up = Clock::now() + kPatience;
    for (;;) {
      proto::Envelope envelope;
      const proto::FrameDecoder::Result result = decoder_.Next(&envelope);
      if (result == proto::FrameDecoder::Result::kFrame) {
        if (envelope.has_heartbeat()) continue;
        return envelope;
      }
      if (result == proto::FrameDecoder::Result::kError || closed_) return std::nullopt;
      const auto left =
          std::chrono::duration_cast<milliseconds>(give_up - Clock::now()).count();
      if (left <= 0) return std::nullopt;
      pollfd fd{socket_.native_handle(), POLLIN, 0};
      if (poll(&fd, 1, static_cast<int>(left)) <= 0) continue;
      std::array<char, 4096> buffer;
      boost::system::error_code ec;
      const size_t bytes = socket_.read_some(asio::buffer(buffer), ec);
      if (ec) {
        closed_ = true;
      } else {
        decoder_.Append(std::string_view(buffer.data(), bytes));
      }
    }
  }
  // Says Hello as `rover` and expects its Welcome.
  void Join(const std::string& rover) {
    SendHello(rover);
    const std::optional<proto::Envelope> welcome = ReadFrame();
    ASSERT_TRUE(welcome.has_value());
    ASSERT_TRUE(welcome->has_welcome()) << welcome->DebugString();
    EXPECT_EQ(welcome->welcome().rover(), rover);
  }
  // The Goodbye the server ends with; then the stream ends.
  std::string ReadGoodbye() {
    const std::optional<proto::Envelope> goodbye = ReadFrame();
    if (!goodbye.has_value() || !goodbye->has_goodbye()) return "(no goodbye)";
    EXPECT_FALSE(ReadFrame().has_value());
    EXPECT_TRUE(closed_) << "the server did not close the connection";
    return goodbye->goodbye().reason();
  }
  void Close() { socket_.close(); }

 private:
  asio::io_context io_;
  tcp::socket socket_;
  proto::FrameDecoder decoder_{proto::kMaxFrameBytes};
  bool closed_ = false;
};

std::string Header(uint32_t length) {
  std::string header(4, '\0');
  header[0] = static_cast<char>(length >> 24);
  header[1] = static_cast<char>((length >> 16) & 0xff);
  header[2] = static_cast<char>((length >> 8) & 0xff);
  header[3] = static_cast<char>(length & 0xff);
  return header;
}

// Two rovers, "a" and "b": "b" is a well-behaved agent, "a" is whatever a test makes it.
// A deadline under test applies to b too, so none is shorter than b needs on a loaded
// machine under sanitizers (b heartbeats every 20 ms and answers at once).
class LinkServerTest : public ::testing::Test {
 protected:
  static LinkServerOptions FastOptions() {
    LinkServerOptions options;
    options.handshake_deadline = milliseconds(3000);
    options.frame_deadline = milliseconds(3000);
    options.reply_deadline = milliseconds(30000);
    options.idle_timeout = milliseconds(3000);
    options.heartbeat_interval = milliseconds(50);
    options.join_deadline = kPatience;
    return options;
  }

  agents::AgentClientOptions ClientOptions(const std::string& rover) const {
    agents::AgentClientOptions options;
    options.port = server_->port();
    options.rover = rover;
    options.token = token_;
    options.heartbeat_interval = milliseconds(20);
    options.idle_timeout = milliseconds(10000);
    return options;
  }

  void StartServer(LinkServerOptions options = FastOptions()) {
    token_ = options.token;
    core::StatusOr<std::unique_ptr<LinkServer>> server =
        LinkServer::Create({"a", "b"}, MakeWelcome, options);
    ASSERT_TRUE(server.ok()) << server.status().message();
    server_ = std::move(*server);
  }

  // Starts rover b's well-behaved agent and checks that it serves.
  void StartHealthyB() {
    agents_.push_back(std::make_unique<AgentThread>(ClientOptions("b"), Echo));
    core::StatusOr<std::unique_ptr<AgentLink>> link = server_->Connect(1, MakeWelcome(1));
    ASSERT_TRUE(link.ok()) << link.status().message();
    b_ = std::move(*link);
    ExpectServes(*b_, "b");
  }

  // Rover a's link, once its agent joined.
  std::unique_ptr<AgentLink> ConnectA() {
    core::StatusOr<std::unique_ptr<AgentLink>> link = server_->Connect(0, MakeWelcome(0));
    EXPECT_TRUE(link.ok()) << link.status().message();
    return link.ok() ? std::move(*link) : nullptr;
  }

  // The server's first refusal, once there is one.
  std::string FirstRefusal() {
    if (!WaitFor([&] { return !server_->refusals().empty(); })) return "(no refusal)";
    return server_->refusals().front();
  }

  void TearDown() override {
    if (server_ != nullptr) server_->Shutdown("test over");
    for (auto& agent : agents_) (void)agent->Join();
  }

  std::string token_;
  std::unique_ptr<LinkServer> server_;
  std::unique_ptr<AgentLink> b_;
  std::vector<std::unique_ptr<AgentThread>> agents_;
};

TEST_F(LinkServerTest, RoundTripThroughAgentClient) {
  StartServer();
  AgentThread agent(ClientOptions(""), Echo);  // an empty rover: the first not joined, "a"
  std::unique_ptr<AgentLink> link = ConnectA();
  ASSERT_NE(link, nullptr);

  proto::Envelope plan;
  plan.mutable_plan_request()->set_time(5);
  plan.mutable_plan_request()->add_jobs("j1");
  link->Send(plan);
  core::StatusOr<proto::Envelope> answer = link->Receive();
  ASSERT_TRUE(answer.ok()) << answer.status().message();
  ASSERT_TRUE(answer->has_plan_reply());
  EXPECT_EQ(answer->plan_reply().makespan(), 15);

  ExpectServes(*link, "a");

  proto::Envelope report;
  report.mutable_report_request();
  link->Send(report);
  answer = link->Receive();
  ASSERT_TRUE(answer.ok()) << answer.status().message();
  EXPECT_TRUE(answer->report().done());

  // The agent was welcomed as rover 0 with the scenario the server was given.
  const proto::Welcome welcome = agent.welcome();
  EXPECT_EQ(welcome.rover(), "a");
  EXPECT_EQ(welcome.rover_index(), 0);
  EXPECT_EQ(welcome.protocol_version(), proto::kLinkProtocolVersion);
  EXPECT_EQ(welcome.scenario().name(), "link-test");
  EXPECT_EQ(welcome.setup().seed(), 100u);

  // A normal end: an empty Goodbye, and the client returns ok.
  link->Close("");
  const core::Status status = agent.Join();
  EXPECT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(server_->refusals().empty());
}

TEST_F(LinkServerTest, AnswerOfTheWrongKindLosesTheAgent) {
  StartServer();
  StartHealthyB();
  RawPeer peer(server_->port());
  peer.Join("a");
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  ASSERT_TRUE(peer.ReadFrame().has_value());
  proto::Envelope wrong;
  wrong.mutable_plan_reply()->set_ok(true);
  peer.Write(proto::EncodeFrame(wrong));
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  ASSERT_FALSE(answer.ok());
  EXPECT_EQ(answer.status().message(),
            "rover 'a' lost: answered observation with plan_reply: expected reply");
  EXPECT_EQ(peer.ReadGoodbye(), "answered observation with plan_reply: expected reply");
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, BytesThatDoNotParse) {
  StartServer();
  StartHealthyB();
  // Before the handshake: refused.
  RawPeer stranger(server_->port());
  stranger.Write(Header(4) + "\x0f\xff\xff\xff");
  const std::string reason = "bad frame: frame of 4 bytes: does not parse as an Envelope";
  EXPECT_EQ(stranger.ReadGoodbye(), reason);
  EXPECT_EQ(FirstRefusal(), stranger.name() + ": " + reason);
  ExpectServes(*b_, "b");

  // After it, while a request waits: the rover is lost.
  RawPeer peer(server_->port());
  peer.Join("a");
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  ASSERT_TRUE(peer.ReadFrame().has_value());
  peer.Write(Header(4) + "\x0f\xff\xff\xff");
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  ASSERT_FALSE(answer.ok());
  EXPECT_EQ(answer.status().message(), "rover 'a' lost: " + reason);
  EXPECT_EQ(peer.ReadGoodbye(), reason);
  // Every later call fails too.
  a->Send(MakeObservation("a", 2));
  EXPECT_FALSE(a->Receive().ok());
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, OversizedLengthRefusedBeforeItsBody) {
  StartServer();
  StartHealthyB();
  RawPeer stranger(server_->port());
  stranger.Write(Header(1u << 20));  // the header only: no body is ever sent
  const std::string reason = "bad frame: frame of 1048576 bytes: over the limit of 4096";
  EXPECT_EQ(stranger.ReadGoodbye(), reason);
  EXPECT_EQ(FirstRefusal(), stranger.name() + ": " + reason);
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, HalfFrameThenSilence) {
  LinkServerOptions options = FastOptions();
  options.frame_deadline = milliseconds(200);
  StartServer(options);
  StartHealthyB();
  RawPeer peer(server_->port());
  peer.Join("a");
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  ASSERT_TRUE(peer.ReadFrame().has_value());
  peer.Write(Header(100) + "0123456789");
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  ASSERT_FALSE(answer.ok());
  const std::string reason = "a frame started and did not end within 200 ms (frame_deadline)";
  EXPECT_EQ(answer.status().message(), "rover 'a' lost: " + reason);
  EXPECT_EQ(peer.ReadGoodbye(), reason);
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, WrongProtocolVersion) {
  StartServer();
  StartHealthyB();
  RawPeer stranger(server_->port());
  stranger.SendHello("a", 7);
  EXPECT_EQ(stranger.ReadGoodbye(), "hello.protocol_version = 7: must be 1");
  EXPECT_EQ(FirstRefusal(), stranger.name() + ": hello.protocol_version = 7: must be 1");
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, UnknownRover) {
  StartServer();
  StartHealthyB();
  RawPeer stranger(server_->port());
  stranger.SendHello("zed");
  const std::string reason = "hello.rover = 'zed': not one of the scenario's rovers (a, b)";
  EXPECT_EQ(stranger.ReadGoodbye(), reason);
  EXPECT_EQ(FirstRefusal(), stranger.name() + ": " + reason);
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, RoverAlreadyConnected) {
  StartServer();
  StartHealthyB();
  RawPeer impostor(server_->port());
  impostor.SendHello("b");
  const std::string reason = "hello.rover = 'b': already connected (one agent per rover)";
  EXPECT_EQ(impostor.ReadGoodbye(), reason);
  EXPECT_EQ(FirstRefusal(), impostor.name() + ": " + reason);
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, ConnectionThatNeverSpeaks) {
  LinkServerOptions options = FastOptions();
  options.handshake_deadline = milliseconds(500);
  StartServer(options);
  StartHealthyB();
  RawPeer mute(server_->port());
  const std::string reason = "no valid Hello within 500 ms (handshake_deadline)";
  EXPECT_EQ(mute.ReadGoodbye(), reason);
  EXPECT_EQ(FirstRefusal(), mute.name() + ": " + reason);
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, WrongOrMissingToken) {
  LinkServerOptions options = FastOptions();
  options.token = "s3cret";
  StartServer(options);
  StartHealthyB();  // its client carries the token
  RawPeer guesser(server_->port());
  guesser.SendHello("a", proto::kLinkProtocolVersion, "guess");
  EXPECT_EQ(guesser.ReadGoodbye(), "hello.token: wrong token");
  RawPeer forgetful(server_->port());
  forgetful.SendHello("a");
  EXPECT_EQ(forgetful.ReadGoodbye(), "hello.token is missing: this coordinator requires a token");
  ASSERT_TRUE(WaitFor([&] { return server_->refusals().size() == 2; }));
  EXPECT_EQ(server_->refusals()[0], guesser.name() + ": hello.token: wrong token");
  EXPECT_EQ(server_->refusals()[1],
            forgetful.name() + ": hello.token is missing: this coordinator requires a token");
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, AgentDisconnectsMidRequest) {
  LinkServerOptions options = FastOptions();
  options.reply_deadline = milliseconds(60000);
  options.idle_timeout = milliseconds(60000);
  StartServer(options);
  StartHealthyB();
  RawPeer peer(server_->port());
  peer.Join("a");
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  ASSERT_TRUE(peer.ReadFrame().has_value());
  const auto start = Clock::now();
  peer.Close();
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  ASSERT_FALSE(answer.ok());
  EXPECT_EQ(answer.status().message(), "rover 'a' lost: its agent disconnected");
  // At once, not after a deadline (both are a minute).
  EXPECT_LT(Clock::now() - start, milliseconds(30000));
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, AgentThatStopsAnsweringMissesItsReplyDeadline) {
  LinkServerOptions options = FastOptions();
  options.reply_deadline = milliseconds(1000);
  StartServer(options);
  StartHealthyB();
  // The handler blocks until released; the client's io thread keeps sending heartbeats,
  // so the agent is lost for its reply deadline, not for silence.
  std::mutex mutex;
  std::condition_variable released_cv;
  bool released = false;
  AgentThread stuck(ClientOptions("a"), [&](const proto::Envelope& request) {
    std::unique_lock<std::mutex> lock(mutex);
    released_cv.wait(lock, [&] { return released; });
    return Echo(request);
  });
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
  }
  released_cv.notify_all();
  ASSERT_FALSE(answer.ok());
  const std::string reason = "no answer to observation within 1000 ms (reply_deadline)";
  EXPECT_EQ(answer.status().message(), "rover 'a' lost: " + reason);
  const core::Status status = stuck.Join();
  EXPECT_EQ(status.message(), "the coordinator said goodbye: " + reason);
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, SilentAgentIsLostForIdleTimeout) {
  LinkServerOptions options = FastOptions();
  options.idle_timeout = milliseconds(1000);
  StartServer(options);
  StartHealthyB();
  RawPeer peer(server_->port());
  peer.Join("a");  // and then says nothing, not even a heartbeat
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  ASSERT_FALSE(answer.ok());
  EXPECT_EQ(answer.status().message(),
            "rover 'a' lost: nothing received for 1000 ms (idle_timeout)");
  EXPECT_EQ(server_->losses().front(), answer.status().message());
  ExpectServes(*b_, "b");
}

TEST_F(LinkServerTest, LostRoverJoinsAgain) {
  StartServer();
  StartHealthyB();
  EXPECT_EQ(server_->Rejoined(0, MakeWelcome(0)), nullptr);
  RawPeer first(server_->port());
  first.Join("a");
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  a->Send(MakeObservation("a", 1));
  ASSERT_TRUE(first.ReadFrame().has_value());
  first.Close();
  ASSERT_FALSE(a->Receive().ok());

  // A restarted agent with the same rover name: accepted and queued for Rejoined().
  AgentThread second(ClientOptions("a"), Echo);
  std::unique_ptr<AgentLink> again;
  ASSERT_TRUE(WaitFor([&] { return (again = server_->Rejoined(0, MakeWelcome(0))) != nullptr; }));
  ExpectServes(*again, "a");
  EXPECT_EQ(server_->Rejoined(0, MakeWelcome(0)), nullptr);  // handed out once
  EXPECT_EQ(server_->Rejoined(1, MakeWelcome(1)), nullptr);

  // A link the host closed frees its rover too.
  again->Close("replanning elsewhere");
  EXPECT_EQ(second.Join().message(), "the coordinator said goodbye: replanning elsewhere");
  AgentThread third(ClientOptions("a"), Echo);
  std::unique_ptr<AgentLink> third_link;
  ASSERT_TRUE(
      WaitFor([&] { return (third_link = server_->Rejoined(0, MakeWelcome(0))) != nullptr; }));
  ExpectServes(*third_link, "a");
  ExpectServes(*b_, "b");
  EXPECT_TRUE(server_->refusals().empty());
}

TEST_F(LinkServerTest, ShutdownSaysGoodbyeToEveryAgent) {
  StartServer();
  AgentThread a_agent(ClientOptions("a"), Echo);
  std::unique_ptr<AgentLink> a = ConnectA();
  ASSERT_NE(a, nullptr);
  StartHealthyB();
  server_->Shutdown("run complete");
  EXPECT_EQ(a_agent.Join().message(), "the coordinator said goodbye: run complete");
  a->Send(MakeObservation("a", 1));
  const core::StatusOr<proto::Envelope> answer = a->Receive();
  ASSERT_FALSE(answer.ok());
  EXPECT_EQ(answer.status().message(), "rover 'a': the link server was shut down ('run complete')");
  EXPECT_FALSE(server_->Connect(0, MakeWelcome(0)).ok());
}

TEST_F(LinkServerTest, ConnectFailsWhenTheAgentNeverJoins) {
  LinkServerOptions options = FastOptions();
  options.join_deadline = milliseconds(100);
  StartServer(options);
  const core::StatusOr<std::unique_ptr<AgentLink>> link = server_->Connect(1, MakeWelcome(1));
  ASSERT_FALSE(link.ok());
  EXPECT_EQ(link.status().message(),
            "rover 'b' (index 1): its agent did not join within 100 ms (join_deadline)");
  EXPECT_FALSE(server_->Connect(2, MakeWelcome(2)).ok());
}

TEST_F(LinkServerTest, AJoinThatTimesOutSaysWhatWasRefusedAndWhatWasLost) {
  LinkServerOptions server_options = FastOptions();
  server_options.join_deadline = milliseconds(200);
  StartServer(server_options);
  agents::AgentClientOptions options = ClientOptions("zed");
  const auto echo = [](const proto::Welcome&) -> core::StatusOr<agents::EnvelopeHandler> {
    return agents::EnvelopeHandler(Echo);
  };
  EXPECT_FALSE(agents::RunAgentClient(options, echo).ok());
  options.rover = "a";
  EXPECT_FALSE(agents::RunAgentClient(options, [](const proto::Welcome&) -> core::StatusOr<agents::EnvelopeHandler> {
                 return core::Status::Error("no such scenario here");
               }).ok());
  ASSERT_TRUE(WaitFor([&] { return !server_->losses().empty(); }));
  const std::string refused = "; refused " + server_->refusals().at(0);
  EXPECT_NE(refused.find(": hello.rover = 'zed': not one of the scenario's rovers (a, b)"), std::string::npos) << refused;
  // Rover a joined and was lost before the host took its link: both are named.
  const core::StatusOr<std::unique_ptr<AgentLink>> a = server_->Connect(0, MakeWelcome(0));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "rover 'a' (index 0): its agent did not join within 200 ms (join_deadline)" + refused +
                "; rover 'a' lost: its agent said goodbye ('cannot serve rover 'a': no such scenario here')");
  // Another rover's loss is not b's.
  const core::StatusOr<std::unique_ptr<AgentLink>> b = server_->Connect(1, MakeWelcome(1));
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().message(), "rover 'b' (index 1): its agent did not join within 200 ms (join_deadline)" + refused);
  // Of many refusals, the last five are named.
  options.rover = "zed";
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(agents::RunAgentClient(options, echo).ok());
  ASSERT_TRUE(WaitFor([&] { return server_->refusals().size() == 7; }));
  const std::string many = server_->Connect(1, MakeWelcome(1)).status().message();
  EXPECT_EQ(many.rfind("rover 'b' (index 1): its agent did not join within 200 ms (join_deadline); "
                       "2 connections refused before; refused ", 0), 0u) << many;
  size_t named = 0;
  for (size_t at = many.find("; refused "); at != std::string::npos; at = many.find("; refused ", at + 1)) ++named;
  EXPECT_EQ(named, 5u) << many;
}

TEST_F(LinkServerTest, ClientReportsRefusalAndUnreachableCoordinator) {
  StartServer();
  agents::AgentClientOptions options = ClientOptions("zed");
  const core::Status refused =
      agents::RunAgentClient(options, [](const proto::Welcome&) -> core::StatusOr<agents::EnvelopeHandler> {
        return agents::EnvelopeHandler(Echo);
      });
  EXPECT_EQ(refused.message(),
            "refused by the coordinator at 127.0.0.1:" + std::to_string(server_->port()) +
                ": hello.rover = 'zed': not one of the scenario's rovers (a, b)");

  // The factory cannot serve the Welcome: the client says so in its Goodbye.
  options.rover = "a";
  const core::Status unserved =
      agents::RunAgentClient(options, [](const proto::Welcome&) -> core::StatusOr<agents::EnvelopeHandler> {
        return core::Status::Error("no such scenario here");
      });
  EXPECT_EQ(unserved.message(), "cannot serve rover 'a': no such scenario here");
  ASSERT_TRUE(WaitFor([&] { return !server_->losses().empty(); }));
  EXPECT_EQ(server_->losses().front(),
            "rover 'a' lost: its agent said goodbye ('cannot serve rover 'a': no such scenario here')");

  // Nobody listens: the connect is retried until its timeout.
  const uint16_t port = server_->port();
  server_.reset();
  options.port = port;
  options.connect_timeout = milliseconds(300);
  const core::Status unreachable = agents::RunAgentClient(
      options, [](const proto::Welcome&) -> core::StatusOr<agents::EnvelopeHandler> {
        return agents::EnvelopeHandler(Echo);
      });
  EXPECT_EQ(unreachable.message().rfind("could not connect to 127.0.0.1:" + std::to_string(port) +
                                            " within 300 ms (",
                                        0),
            0u)
      << unreachable.message();
}

}  // namespace
}  // namespace roverloop::coordinator
