#include "coordinator/link_server.h"

#include <array>
#include <boost/asio.hpp>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <optional>
#include <set>
#include <utility>

#include "core/check.h"
#include "proto/link_frame.h"

namespace roverloop::coordinator {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using boost::system::error_code;

namespace {

std::string Millis(std::chrono::milliseconds duration) {
  return std::to_string(duration.count()) + " ms";
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

}  // namespace

class Connection;

/// What the server's thread and the host's thread share: the io_context, the rovers'
/// slots and the logs. Links hold it too, so it outlives the server object while a link
/// is still in the host's hands.
struct LinkServerCore {
  /// A rover's connections: `live` is bound to it (from the accepted Hello until the
  /// link is lost or closed), `pending` is the same connection until the host takes it.
  struct Slot {
    std::shared_ptr<Connection> live;
    std::shared_ptr<Connection> pending;
    bool joined_once = false;
  };

  LinkServerCore(std::vector<std::string> names, std::function<proto::Welcome(int)> make_welcome,
                 LinkServerOptions server_options)
      : acceptor(io),
        rover_names(std::move(names)),
        welcome(std::move(make_welcome)),
        options(std::move(server_options)),
        slots(rover_names.size()) {}

  void StartAccept();
  /// Checks `hello` and binds the connection to its rover; the error is the reason to
  /// refuse it.
  core::StatusOr<int> Admit(const std::shared_ptr<Connection>& connection,
                            const proto::Hello& hello);
  /// The connection's Welcome went out: the host may take it.
  void Publish(const std::shared_ptr<Connection>& connection, int rover);
  /// The connection is lost or closed: its rover is free to join again.
  void Release(const Connection* connection, int rover);
  /// The connection is closed for good.
  void Forget(const std::shared_ptr<Connection>& connection);
  void Refused(const std::string& entry);
  void Lost(const std::string& entry);
  const std::string& name(int rover) const { return rover_names[static_cast<size_t>(rover)]; }

  // The io_context comes first: the connections' sockets and timers die before it.
  asio::io_context io;
  tcp::acceptor acceptor;
  const std::vector<std::string> rover_names;
  const std::function<proto::Welcome(int)> welcome;
  const LinkServerOptions options;

  // Server thread only.
  std::set<std::shared_ptr<Connection>> connections;

  mutable std::mutex mutex;
  std::condition_variable joined;  // a slot got a pending connection, or shut down
  std::vector<Slot> slots;
  std::vector<std::string> refusals;
  std::vector<std::string> losses;
  bool shut_down = false;
};

/// One accepted socket. Its io state belongs to the server's thread; the mailbox
/// (answer, error, under `mutex`) is shared with the host's link.
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(LinkServerCore* core, tcp::socket socket)
      : core_(core),
        socket_(std::move(socket)),
        handshake_timer_(core->io),
        frame_timer_(core->io),
        idle_timer_(core->io),
        reply_timer_(core->io),
        heartbeat_timer_(core->io),
        linger_timer_(core->io),
        decoder_(proto::kMaxHandshakeFrameBytes) {
    error_code ec;
    const tcp::endpoint remote = socket_.remote_endpoint(ec);
    peer_ = ec ? "unknown peer" : remote.address().to_string() + ":" + std::to_string(remote.port());
    socket_.set_option(tcp::no_delay(true), ec);
  }

  // --- Server thread ---

  void Start() {
    Arm(handshake_timer_, Clock::now() + core_->options.handshake_deadline,
        &Connection::OnHandshakeDeadline);
    StartRead();
  }

  /// The host sent a request: write it and start its deadline.
  void SendRequest(const std::string& frame, proto::Envelope::BodyCase body) {
    if (phase_ != Phase::kJoined) return;
    outstanding_ = body;
    Arm(reply_timer_, Clock::now() + core_->options.reply_deadline, &Connection::OnReplyDeadline);
    Queue(frame);
  }

  /// Ends the connection: with a Goodbye carrying `goodbye` when set, after which the
  /// socket closes once written (or after a short linger). `error` is what the link's
  /// Receive says from now on.
  void BeginClose(std::optional<std::string> goodbye, const std::string& error) {
    if (phase_ == Phase::kClosing || phase_ == Phase::kClosed) return;
    const bool was_joined = phase_ == Phase::kJoined;
    phase_ = Phase::kClosing;
    for (asio::steady_timer* timer :
         {&handshake_timer_, &frame_timer_, &idle_timer_, &reply_timer_, &heartbeat_timer_}) {
      Disarm(*timer);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dead_ = true;
      if (!error_) error_ = error;
    }
    cv_.notify_all();
    if (was_joined) core_->Release(this, rover_);
    if (goodbye && socket_.is_open()) {
      proto::Envelope envelope;
      envelope.mutable_goodbye()->set_reason(*goodbye);
      write_queue_.push_back(proto::EncodeFrame(envelope));
      if (!writing_) WriteNext();
      Arm(linger_timer_, Clock::now() + std::chrono::milliseconds(1000),
          &Connection::FinishClose);
    } else {
      FinishClose();
    }
  }

  // --- Host thread (the link) ---

  /// The link's Send: records the request and hands its frame to the server's thread.
  void PostRequest(const proto::Envelope& request) {
    const proto::Envelope::BodyCase body = request.body_case();
    ROVERLOOP_CHECK(ExpectedAnswer(body) != proto::Envelope::BODY_NOT_SET);
    std::string frame = proto::EncodeFrame(request);
    std::lock_guard<std::mutex> lock(mutex_);
    ROVERLOOP_CHECK(!awaiting_);  // at most one request outstanding (AgentLink::Send)
    awaiting_ = true;
    request_ = body;
    answer_.reset();
    if (dead_) return;  // Receive reports why
    asio::post(core_->io, [self = shared_from_this(), frame = std::move(frame), body] {
      self->SendRequest(frame, body);
    });
  }

  /// The link's Receive.
  core::StatusOr<proto::Envelope> WaitAnswer() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!awaiting_) {
      if (error_) return core::Status::Error(*error_);
      return core::Status::Error(Who() + ": Receive with no request outstanding");
    }
    cv_.wait(lock, [this] { return answer_.has_value() || error_.has_value(); });
    awaiting_ = false;
    if (!answer_) return core::Status::Error(*error_);
    proto::Envelope answer = std::move(*answer_);
    answer_.reset();
    const core::Status checked = CheckAnswer(request_, answer);
    if (checked.ok()) return answer;
    const std::string reason = checked.message();
    const std::string error = Who() + " lost: " + reason;
    if (!error_) error_ = error;
    if (!dead_) {
      dead_ = true;
      asio::post(core_->io, [self = shared_from_this(), reason] { self->Fail(reason, true); });
    }
    return core::Status::Error(error);
  }

  /// The link's Close.
  void PostClose(const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (dead_) return;
    dead_ = true;
    error_ = Who() + ": the link was closed by the coordinator";
    asio::post(core_->io, [self = shared_from_this(), reason] {
      self->BeginClose(reason, "");
      self->core_->Lost(self->Who() + " lost: closed by the coordinator" +
                        (reason.empty() ? "" : " ('" + reason + "')"));
    });
  }

  /// "rover 'name'" (only once joined).
  std::string Who() const { return "rover '" + core_->name(rover_) + "'"; }
  /// Who() once joined, else the peer's address.
  std::string Name() const { return rover_ >= 0 ? Who() : peer_; }

 private:
  enum class Phase { kHandshake, kJoined, kClosing, kClosed };
  using Handler = void (Connection::*)();

  // A timer whose handler runs only if it fired at the expiry last set (a handler
  // already queued when the timer is re-armed or disarmed finds a later expiry).
  void Arm(asio::steady_timer& timer, Clock::time_point at, Handler on_fire) {
    timer.expires_at(at);
    timer.async_wait([self = shared_from_this(), &timer, on_fire](const error_code& ec) {
      if (ec || timer.expiry() > Clock::now() || self->phase_ == Phase::kClosed) return;
      ((*self).*on_fire)();
    });
  }
  static void Disarm(asio::steady_timer& timer) { timer.expires_at(Clock::time_point::max()); }

  void StartRead() {
    socket_.async_read_some(asio::buffer(read_buffer_),
                            [self = shared_from_this()](const error_code& ec, size_t bytes) {
                              self->OnRead(ec, bytes);
                            });
  }

  void OnRead(const error_code& ec, size_t bytes) {
    if (phase_ != Phase::kHandshake && phase_ != Phase::kJoined) return;
    if (ec) {
      Fail(ec == asio::error::eof ? std::string("its agent disconnected")
                                  : "its agent disconnected (" + ec.message() + ")",
           false);
      return;
    }
    if (phase_ == Phase::kJoined) {
      Arm(idle_timer_, Clock::now() + core_->options.idle_timeout, &Connection::OnIdle);
    }
    decoder_.Append(std::string_view(read_buffer_.data(), bytes));
    proto::Envelope envelope;
    bool completed_frame = false;
    while (phase_ == Phase::kHandshake || phase_ == Phase::kJoined) {
      const proto::FrameDecoder::Result result = decoder_.Next(&envelope);
      if (result == proto::FrameDecoder::Result::kNeedMore) break;
      if (result == proto::FrameDecoder::Result::kError) {
        Fail("bad frame: " + decoder_.error(), true);
        return;
      }
      completed_frame = true;
      OnFrame(envelope);
    }
    if (phase_ != Phase::kHandshake && phase_ != Phase::kJoined) return;
    // The frame deadline runs from the first byte of the frame now buffered.
    if (!decoder_.mid_frame()) {
      Disarm(frame_timer_);
      frame_started_ = false;
    } else if (!frame_started_ || completed_frame) {
      frame_started_ = true;
      Arm(frame_timer_, Clock::now() + core_->options.frame_deadline,
          &Connection::OnFrameDeadline);
    }
    StartRead();
  }

  void OnFrame(const proto::Envelope& envelope) {
    if (phase_ == Phase::kHandshake) {
      OnHandshakeFrame(envelope);
      return;
    }
    switch (envelope.body_case()) {
      case proto::Envelope::kHeartbeat:
        return;  // it only proves the agent alive (the idle timer was reset)
      case proto::Envelope::kGoodbye:
        Fail(envelope.goodbye().reason().empty()
                 ? std::string("its agent said goodbye")
                 : "its agent said goodbye ('" + envelope.goodbye().reason() + "')",
             false);
        return;
      case proto::Envelope::kHello:
        Fail("sent a second Hello after the handshake", true);
        return;
      default:
        break;
    }
    if (outstanding_ == proto::Envelope::BODY_NOT_SET) {
      Fail("sent " + proto::EnvelopeBodyName(envelope.body_case()) + " with no request outstanding", true);
      return;
    }
    outstanding_ = proto::Envelope::BODY_NOT_SET;
    Disarm(reply_timer_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      answer_ = envelope;
    }
    cv_.notify_all();
  }

  void OnHandshakeFrame(const proto::Envelope& envelope) {
    if (!envelope.has_hello()) {
      Fail("the first frame must be a Hello, not " + proto::EnvelopeBodyName(envelope.body_case()), true);
      return;
    }
    const core::StatusOr<int> rover = core_->Admit(shared_from_this(), envelope.hello());
    if (!rover.ok()) {
      Fail(rover.status().message(), true);
      return;
    }
    rover_ = *rover;
    phase_ = Phase::kJoined;
    decoder_.set_max_frame_bytes(proto::kMaxFrameBytes);
    Disarm(handshake_timer_);
    proto::Envelope welcome;
    try {
      *welcome.mutable_welcome() = core_->welcome(rover_);
    } catch (const std::exception& e) {
      Fail(std::string("the coordinator could not build its Welcome: ") + e.what(), true);
      return;
    }
    welcome.mutable_welcome()->set_protocol_version(proto::kLinkProtocolVersion);
    welcome.mutable_welcome()->set_rover(core_->name(rover_));
    welcome.mutable_welcome()->set_rover_index(rover_);
    Queue(proto::EncodeFrame(welcome));
    Arm(idle_timer_, Clock::now() + core_->options.idle_timeout, &Connection::OnIdle);
    Arm(heartbeat_timer_, last_write_ + core_->options.heartbeat_interval,
        &Connection::OnHeartbeatTimer);
    if (phase_ == Phase::kJoined) core_->Publish(shared_from_this(), rover_);
  }

  /// Ends the connection for `reason`: a refusal before the handshake, a loss after.
  void Fail(const std::string& reason, bool say_goodbye) {
    if (phase_ == Phase::kHandshake) {
      core_->Refused(peer_ + ": " + reason);
      BeginClose(say_goodbye ? std::optional<std::string>(reason) : std::nullopt, reason);
    } else if (phase_ == Phase::kJoined) {
      const std::string error = Who() + " lost: " + reason;
      core_->Lost(error);
      BeginClose(say_goodbye ? std::optional<std::string>(reason) : std::nullopt, error);
    }
  }

  void Queue(std::string frame) {
    if (phase_ != Phase::kHandshake && phase_ != Phase::kJoined) return;
    if (write_queue_.size() >= core_->options.max_send_queue) {
      Fail(std::to_string(write_queue_.size()) + " frames queued unsent: over max_send_queue = " +
               std::to_string(core_->options.max_send_queue),
           false);
      return;
    }
    write_queue_.push_back(std::move(frame));
    last_write_ = Clock::now();
    if (!writing_) WriteNext();
  }

  void WriteNext() {
    writing_ = true;
    asio::async_write(socket_, asio::buffer(write_queue_.front()),
                      [self = shared_from_this()](const error_code& ec, size_t) {
                        self->OnWrite(ec);
                      });
  }

  void OnWrite(const error_code& ec) {
    writing_ = false;
    if (phase_ == Phase::kClosed) return;
    if (ec) {
      if (phase_ == Phase::kClosing) {
        FinishClose();
      } else {
        Fail("its agent disconnected (" + ec.message() + ")", false);
      }
      return;
    }
    write_queue_.pop_front();
    if (!write_queue_.empty()) {
      WriteNext();
    } else if (phase_ == Phase::kClosing) {
      FinishClose();
    }
  }

  void FinishClose() {
    if (phase_ == Phase::kClosed) return;
    phase_ = Phase::kClosed;
    error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    Disarm(linger_timer_);
    core_->Forget(shared_from_this());
  }

  void OnHandshakeDeadline() {
    if (phase_ != Phase::kHandshake) return;
    Fail("no valid Hello within " + Millis(core_->options.handshake_deadline) +
             " (handshake_deadline)",
         true);
  }
  void OnFrameDeadline() {
    Fail("a frame started and did not end within " + Millis(core_->options.frame_deadline) +
             " (frame_deadline)",
         true);
  }
  void OnIdle() {
    if (phase_ != Phase::kJoined) return;
    Fail("nothing received for " + Millis(core_->options.idle_timeout) + " (idle_timeout)", true);
  }
  void OnReplyDeadline() {
    if (phase_ != Phase::kJoined || outstanding_ == proto::Envelope::BODY_NOT_SET) return;
    Fail("no answer to " + proto::EnvelopeBodyName(outstanding_) + " within " +
             Millis(core_->options.reply_deadline) + " (reply_deadline)",
         true);
  }
  void OnHeartbeatTimer() {
    if (phase_ != Phase::kJoined) return;
    const auto interval = core_->options.heartbeat_interval;
    if (Clock::now() - last_write_ >= interval) {
      proto::Envelope heartbeat;
      heartbeat.mutable_heartbeat();
      Queue(proto::EncodeFrame(heartbeat));
    }
    if (phase_ == Phase::kJoined) {
      Arm(heartbeat_timer_, last_write_ + interval, &Connection::OnHeartbeatTimer);
    }
  }

  LinkServerCore* core_;
  tcp::socket socket_;
  asio::steady_timer handshake_timer_;
  asio::steady_timer frame_timer_;
  asio::steady_timer idle_timer_;
  asio::steady_timer reply_timer_;
  asio::steady_timer heartbeat_timer_;
  asio::steady_timer linger_timer_;
  proto::FrameDecoder decoder_;
  std::array<char, 16384> read_buffer_;
  std::deque<std::string> write_queue_;
  bool writing_ = false;
  bool frame_started_ = false;
  Phase phase_ = Phase::kHandshake;
  int rover_ = -1;
  std::string peer_;
  Clock::time_point last_write_ = Clock::now();
  proto::Envelope::BodyCase outstanding_ = proto::Envelope::BODY_NOT_SET;

  // Shared with the host's thread.
  std::mutex mutex_;
  std::condition_variable cv_;
  bool awaiting_ = false;  // a request was sent and not yet received
  proto::Envelope::BodyCase request_ = proto::Envelope::BODY_NOT_SET;
  std::optional<proto::Envelope> answer_;
  std::optional<std::string> error_;
  bool dead_ = false;  // nothing more is posted to the server's thread
};

void LinkServerCore::StartAccept() {
  acceptor.async_accept([this](const error_code& ec, tcp::socket socket) {
    if (!acceptor.is_open()) return;
    if (!ec) {
      auto connection = std::make_shared<Connection>(this, std::move(socket));
      connections.insert(connection);
      connection->Start();
    }
    StartAccept();
  });
}

core::StatusOr<int> LinkServerCore::Admit(const std::shared_ptr<Connection>& connection,
                                          const proto::Hello& hello) {
  if (hello.protocol_version() != proto::kLinkProtocolVersion) {
    return core::Status::Error("hello.protocol_version = " +
                               std::to_string(hello.protocol_version()) + ": must be " +
                               std::to_string(proto::kLinkProtocolVersion));
  }
  if (!options.token.empty() && hello.token() != options.token) {
    return core::Status::Error(hello.token().empty()
                                   ? "hello.token is missing: this coordinator requires a token"
                                   : "hello.token: wrong token");
  }
  std::lock_guard<std::mutex> lock(mutex);
  int rover = -1;
  if (hello.rover().empty()) {
    for (size_t r = 0; r < slots.size() && rover < 0; ++r) {
      if (!slots[r].joined_once && slots[r].live == nullptr) rover = static_cast<int>(r);
    }
    if (rover < 0) {
      return core::Status::Error("hello.rover is empty and every rover has joined (" +
                                 JoinNames(rover_names) + ")");
    }
  } else {
    for (size_t r = 0; r < rover_names.size() && rover < 0; ++r) {
      if (rover_names[r] == hello.rover()) rover = static_cast<int>(r);
    }
    if (rover < 0) {
      return core::Status::Error("hello.rover = '" + hello.rover() +
                                 "': not one of the scenario's rovers (" + JoinNames(rover_names) +
                                 ")");
    }
    if (slots[static_cast<size_t>(rover)].live != nullptr) {
      return core::Status::Error("hello.rover = '" + hello.rover() +
                                 "': already connected (one agent per rover)");
    }
  }
  Slot& slot = slots[static_cast<size_t>(rover)];
  slot.live = connection;
  slot.joined_once = true;
  return rover;
}

void LinkServerCore::Publish(const std::shared_ptr<Connection>& connection, int rover) {
  {
    std::lock_guard<std::mutex> lock(mutex);
    Slot& slot = slots[static_cast<size_t>(rover)];
    if (slot.live == connection) slot.pending = connection;
  }
  joined.notify_all();
}

void LinkServerCore::Release(const Connection* connection, int rover) {
  std::lock_guard<std::mutex> lock(mutex);
  Slot& slot = slots[static_cast<size_t>(rover)];
  if (slot.live.get() == connection) slot.live.reset();
  if (slot.pending.get() == connection) slot.pending.reset();
}

void LinkServerCore::Forget(const std::shared_ptr<Connection>& connection) {
  connections.erase(connection);
}

void LinkServerCore::Refused(const std::string& entry) {
  std::lock_guard<std::mutex> lock(mutex);
  refusals.push_back(entry);
}

void LinkServerCore::Lost(const std::string& entry) {
  std::lock_guard<std::mutex> lock(mutex);
  losses.push_back(entry);
}

namespace {

/// The host's end of one joined connection.
class TcpAgentLink : public AgentLink {
 public:
  TcpAgentLink(std::shared_ptr<LinkServerCore> core, std::shared_ptr<Connection> connection)
      : core_(std::move(core)), connection_(std::move(connection)) {}
  ~TcpAgentLink() override { connection_->PostClose(""); }

  void Send(const proto::Envelope& request) override { connection_->PostRequest(request); }
  core::StatusOr<proto::Envelope> Receive() override { return connection_->WaitAnswer(); }
  void Close(const std::string& reason) override { connection_->PostClose(reason); }

 private:
  std::shared_ptr<LinkServerCore> core_;  // keeps the io_context alive for the connection
  std::shared_ptr<Connection> connection_;
};

core::Status CheckPositive(const char* field, std::chrono::milliseconds value) {
  if (value.count() > 0) return core::Status();
  return core::Status::Error(std::string("options.") + field + " = " + Millis(value) +
                             ": must be > 0");
}

}  // namespace

core::StatusOr<std::unique_ptr<LinkServer>> LinkServer::Create(
    std::vector<std::string> rover_names, std::function<proto::Welcome(int rover)> welcome,
    LinkServerOptions options) {
  if (rover_names.empty()) {
    return core::Status::Error("rover_names is empty: a scenario has at least one rover");
  }
  const std::pair<const char*, std::chrono::milliseconds> durations[] = {
      {"handshake_deadline", options.handshake_deadline},
      {"frame_deadline", options.frame_deadline},
      {"reply_deadline", options.reply_deadline},
      {"idle_timeout", options.idle_timeout},
      {"heartbeat_interval", options.heartbeat_interval},
      {"join_deadline", options.join_deadline}};
  for (const auto& [field, value] : durations) {
    if (core::Status status = CheckPositive(field, value); !status.ok()) return status;
  }
  if (options.max_send_queue == 0) {
    return core::Status::Error("options.max_send_queue = 0: must be > 0");
  }
  error_code ec;
  const asio::ip::address address = asio::ip::make_address(options.host, ec);
  if (ec) {
    return core::Status::Error("options.host = '" + options.host +
                               "': not an IP address (" + ec.message() + ")");
  }
  auto core = std::make_shared<LinkServerCore>(std::move(rover_names), std::move(welcome),
                                               std::move(options));
  const tcp::endpoint endpoint(address, core->options.port);
  const std::string where = core->options.host + ":" + std::to_string(core->options.port);
  // Each step runs only while the previous succeeded; the first error is reported.
  core->acceptor.open(endpoint.protocol(), ec);
  if (!ec) core->acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) core->acceptor.bind(endpoint, ec);
  if (!ec) core->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    return core::Status::Error("options.port = " + std::to_string(core->options.port) +
                               ": cannot listen on " + where + " (" + ec.message() + ")");
  }
  const uint16_t port = core->acceptor.local_endpoint(ec).port();
  core->StartAccept();
  return std::unique_ptr<LinkServer>(new LinkServer(std::move(core), port));
}

LinkServer::LinkServer(std::shared_ptr<LinkServerCore> core, uint16_t port)
    : core_(std::move(core)), port_(port) {
  io_thread_ = std::thread([core = core_.get()] {
    // No exception escapes a handler by design; should one still, the server goes on.
    for (;;) {
      try {
        core->io.run();
        return;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "roverloop: link server: unexpected exception: %s\n", e.what());
      }
    }
  });
}

LinkServer::~LinkServer() {
  Shutdown("the coordinator stopped");
  io_thread_.join();
}

core::StatusOr<std::unique_ptr<AgentLink>> LinkServer::Connect(int rover,
                                                               const proto::Welcome& welcome) {
  (void)welcome;
  const int rovers = static_cast<int>(core_->rover_names.size());
  if (rover < 0 || rover >= rovers) {
    return core::Status::Error("rover = " + std::to_string(rover) + ": not one of the " +
                               std::to_string(rovers) + " rovers (0 to " +
                               std::to_string(rovers - 1) + ")");
  }
  std::unique_lock<std::mutex> lock(core_->mutex);
  LinkServerCore::Slot& slot = core_->slots[static_cast<size_t>(rover)];
  const bool ready = core_->joined.wait_for(lock, core_->options.join_deadline, [&] {
    return slot.pending != nullptr || core_->shut_down;
  });
  if (slot.pending == nullptr) {
    // What may say why: the connections refused so far (the last few), and this rover's
    // links lost.
    constexpr size_t kShown = 5;
    const std::string who = "rover '" + core_->name(rover) + "'";
    const std::vector<std::string>& refusals = core_->refusals;
    std::string seen;
    if (refusals.size() > kShown) seen += "; " + std::to_string(refusals.size() - kShown) + " connections refused before";
    for (size_t i = refusals.size() > kShown ? refusals.size() - kShown : 0; i < refusals.size(); ++i) {
      seen += "; refused " + refusals[i];
    }
    for (const std::string& loss : core_->losses) {
      if (loss.rfind(who + " ", 0) == 0) seen += "; " + loss;
    }
    return core::Status::Error(
        who + " (index " + std::to_string(rover) + "): " +
        (ready ? std::string("the link server was shut down before its agent joined")
               : "its agent did not join within " + Millis(core_->options.join_deadline) +
                     " (join_deadline)") +
        seen);
  }
  std::shared_ptr<Connection> connection = std::move(slot.pending);
  slot.pending.reset();
  return std::unique_ptr<AgentLink>(new TcpAgentLink(core_, std::move(connection)));
}

std::unique_ptr<AgentLink> LinkServer::Rejoined(int rover, const proto::Welcome& welcome) {
  (void)welcome;
  if (rover < 0 || rover >= static_cast<int>(core_->rover_names.size())) return nullptr;
  std::lock_guard<std::mutex> lock(core_->mutex);
  LinkServerCore::Slot& slot = core_->slots[static_cast<size_t>(rover)];
  if (slot.pending == nullptr) return nullptr;
  std::shared_ptr<Connection> connection = std::move(slot.pending);
  slot.pending.reset();
  return std::make_unique<TcpAgentLink>(core_, std::move(connection));
}

std::vector<std::string> LinkServer::refusals() const {
  std::lock_guard<std::mutex> lock(core_->mutex);
  return core_->refusals;
}

std::vector<std::string> LinkServer::losses() const {
  std::lock_guard<std::mutex> lock(core_->mutex);
  return core_->losses;
}

void LinkServer::Shutdown(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(core_->mutex);
    if (core_->shut_down) return;
    core_->shut_down = true;
  }
  core_->joined.notify_all();
  std::promise<void> done;
  asio::post(core_->io, [core = core_.get(), &reason, &done] {
    error_code ignored;
    core->acceptor.close(ignored);
    // BeginClose may Forget a connection: iterate over a copy.
    const std::set<std::shared_ptr<Connection>> connections = core->connections;
    for (const std::shared_ptr<Connection>& connection : connections) {
      connection->BeginClose(reason, connection->Name() + ": the link server was shut down ('" +
                                         reason + "')");
    }
    done.set_value();
  });
  done.get_future().wait();
}

}  // namespace roverloop::coordinator
