#include "agents/agent_client.h"

#include <array>
#include <boost/asio.hpp>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "proto/link_frame.h"

namespace roverloop::agents {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using boost::system::error_code;

namespace {

std::string Millis(std::chrono::milliseconds duration) {
  return std::to_string(duration.count()) + " ms";
}

std::string BodyName(proto::Envelope::BodyCase body) {
  if (body == proto::Envelope::BODY_NOT_SET) return "an empty envelope";
  const auto* field = proto::Envelope::descriptor()->FindFieldByNumber(static_cast<int>(body));
  return field != nullptr ? field->name() : "field " + std::to_string(static_cast<int>(body));
}

/// One client session. Everything but the worker runs on the thread that calls Run().
class AgentClient {
 public:
  AgentClient(const AgentClientOptions& options, const SessionFactory& make_session)
      : options_(options),
        make_session_(make_session),
        where_(options.host + ":" + std::to_string(options.port)),
        socket_(io_),
        retry_timer_(io_),
        idle_timer_(io_),
        heartbeat_timer_(io_),
        linger_timer_(io_),
        decoder_(proto::kMaxFrameBytes) {}

  ~AgentClient() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_worker_ = true;
    }
    work_ready_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  core::Status Run() {
    error_code ec;
    tcp::resolver resolver(io_);
    endpoints_ = resolver.resolve(options_.host, std::to_string(options_.port), ec);
    if (ec) {
      return core::Status::Error("options.host = '" + options_.host + "': cannot resolve it (" +
                                 ec.message() + ")");
    }
    connect_deadline_ = Clock::now() + options_.connect_timeout;
    StartConnect();
    // No exception escapes a handler by design; should one still, the session ends.
    try {
      io_.run();
    } catch (const std::exception& e) {
      if (!result_) result_ = core::Status::Error(std::string("unexpected exception: ") + e.what());
    }
    return result_ ? *result_ : core::Status::Error("the client stopped without a result");
  }

 private:
  enum class Phase { kConnecting, kWaitingWelcome, kServing, kClosing, kClosed };
  using Handler = void (AgentClient::*)();

  void Arm(asio::steady_timer& timer, Clock::time_point at, Handler on_fire) {
    timer.expires_at(at);
    timer.async_wait([this, &timer, on_fire](const error_code& ec) {
      if (ec || timer.expiry() > Clock::now() || phase_ == Phase::kClosed) return;
      (this->*on_fire)();
    });
  }
  static void Disarm(asio::steady_timer& timer) { timer.expires_at(Clock::time_point::max()); }

  void StartConnect() {
    asio::async_connect(socket_, endpoints_, [this](const error_code& ec, const tcp::endpoint&) {
      if (phase_ != Phase::kConnecting) return;
      if (ec) {
        if (Clock::now() + kRetryPause >= connect_deadline_) {
          Finish(core::Status::Error("could not connect to " + where_ + " within " +
                                     Millis(options_.connect_timeout) + " (" + ec.message() +
                                     ")"),
                 std::nullopt);
          return;
        }
        error_code ignored;
        socket_.close(ignored);
        Arm(retry_timer_, Clock::now() + kRetryPause, &AgentClient::StartConnect);
        return;
      }
      OnConnected();
    });
  }

  void OnConnected() {
    error_code ignored;
    socket_.set_option(tcp::no_delay(true), ignored);
    phase_ = Phase::kWaitingWelcome;
    proto::Envelope hello;
    hello.mutable_hello()->set_protocol_version(proto::kLinkProtocolVersion);
    hello.mutable_hello()->set_rover(options_.rover);
    hello.mutable_hello()->set_token(options_.token);
    Queue(proto::EncodeFrame(hello));
    Arm(idle_timer_, Clock::now() + options_.idle_timeout, &AgentClient::OnIdle);
    Arm(heartbeat_timer_, last_write_ + options_.heartbeat_interval,
        &AgentClient::OnHeartbeatTimer);
    StartRead();
  }

  bool Open() const { return phase_ == Phase::kWaitingWelcome || phase_ == Phase::kServing; }

  void StartRead() {
    socket_.async_read_some(asio::buffer(read_buffer_), [this](const error_code& ec, size_t n) {
      OnRead(ec, n);
    });
  }

  void OnRead(const error_code& ec, size_t bytes) {
    if (!Open()) return;
    if (ec) {
      Finish(core::Status::Error("disconnected from " + where_ + " (" + ec.message() + ")"),
             std::nullopt);
      return;
    }
    Arm(idle_timer_, Clock::now() + options_.idle_timeout, &AgentClient::OnIdle);
    decoder_.Append(std::string_view(read_buffer_.data(), bytes));
    proto::Envelope envelope;
    while (Open()) {
      const proto::FrameDecoder::Result result = decoder_.Next(&envelope);
      if (result == proto::FrameDecoder::Result::kNeedMore) break;
      if (result == proto::FrameDecoder::Result::kError) {
        Fail("bad frame from " + where_ + ": " + decoder_.error());
        return;
      }
      OnFrame(envelope);
    }
    if (Open()) StartRead();
  }

  void OnFrame(const proto::Envelope& envelope) {
    switch (envelope.body_case()) {
      case proto::Envelope::kHeartbeat:
        return;
      case proto::Envelope::kGoodbye: {
        const std::string& reason = envelope.goodbye().reason();
        if (phase_ == Phase::kWaitingWelcome) {
          Finish(core::Status::Error("refused by the coordinator at " + where_ + ": " + reason),
                 std::nullopt);
        } else if (reason.empty()) {
          Finish(core::Status(), std::nullopt);
        } else {
          Finish(core::Status::Error("the coordinator said goodbye: " + reason), std::nullopt);
        }
        return;
      }
      case proto::Envelope::kWelcome:
        if (phase_ == Phase::kWaitingWelcome) {
          OnWelcome(envelope.welcome());
        } else {
          Fail("the coordinator sent a second Welcome");
        }
        return;
      case proto::Envelope::kHello:
        Fail("the coordinator sent a Hello");
        return;
      default:
        break;
    }
    if (phase_ == Phase::kWaitingWelcome) {
      Fail("the coordinator sent " + BodyName(envelope.body_case()) + " before its Welcome");
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      requests_.push_back(envelope);
    }
    work_ready_.notify_one();
  }

  void OnWelcome(const proto::Welcome& welcome) {
    if (welcome.protocol_version() != proto::kLinkProtocolVersion) {
      Fail("welcome.protocol_version = " + std::to_string(welcome.protocol_version()) +
           ": must be " + std::to_string(proto::kLinkProtocolVersion));
      return;
    }
    // The session is built on the worker too: heartbeats go on while it is made.
    phase_ = Phase::kServing;
    worker_ = std::thread([this, welcome] { Work(welcome); });
  }

  /// The worker: answers requests in order and hands each answer to the io thread.
  void Work(const proto::Welcome& welcome) {
    core::StatusOr<EnvelopeHandler> handler = core::Status::Error("no handler");
    try {
      handler = make_session_(welcome);
    } catch (const std::exception& e) {
      handler = core::Status::Error(std::string("the session factory threw: ") + e.what());
    }
    if (!handler.ok()) {
      const std::string reason =
          "cannot serve rover '" + welcome.rover() + "': " + handler.status().message();
      asio::post(io_, [this, reason] { Fail(reason); });
      return;
    }
    handler_ = std::move(*handler);
    for (;;) {
      proto::Envelope request;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_ready_.wait(lock, [this] { return stop_worker_ || !requests_.empty(); });
        if (stop_worker_) return;
        request = std::move(requests_.front());
        requests_.pop_front();
      }
      std::optional<proto::Envelope> answer;
      std::string failure;
      try {
        answer = handler_(request);
      } catch (const std::exception& e) {
        failure = std::string("the agent's handler threw on ") + BodyName(request.body_case()) +
                  ": " + e.what();
      }
      std::string frame = answer ? proto::EncodeFrame(*answer) : std::string();
      asio::post(io_, [this, frame = std::move(frame), failure] {
        if (!failure.empty()) {
          Fail(failure);
        } else if (phase_ == Phase::kServing) {
          Queue(frame);
        }
      });
    }
  }

  /// Ends the session with an error, telling the coordinator why.
  void Fail(const std::string& reason) { Finish(core::Status::Error(reason), reason); }

  void Finish(core::Status status, std::optional<std::string> goodbye) {
    if (phase_ == Phase::kClosing || phase_ == Phase::kClosed) return;
    result_ = std::move(status);
    phase_ = Phase::kClosing;
    for (asio::steady_timer* timer : {&retry_timer_, &idle_timer_, &heartbeat_timer_}) {
      Disarm(*timer);
    }
    if (goodbye && socket_.is_open()) {
      proto::Envelope envelope;
      envelope.mutable_goodbye()->set_reason(*goodbye);
      write_queue_.push_back(proto::EncodeFrame(envelope));
      if (!writing_) WriteNext();
      Arm(linger_timer_, Clock::now() + std::chrono::milliseconds(1000),
          &AgentClient::FinishClose);
    } else {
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
    // The worker may still post answers: stop the loop rather than wait for it to idle.
    io_.stop();
  }

  void Queue(std::string frame) {
    if (!Open()) return;
    write_queue_.push_back(std::move(frame));
    last_write_ = Clock::now();
    if (!writing_) WriteNext();
  }

  void WriteNext() {
    writing_ = true;
    asio::async_write(socket_, asio::buffer(write_queue_.front()),
                      [this](const error_code& ec, size_t) { OnWrite(ec); });
  }

  void OnWrite(const error_code& ec) {
    writing_ = false;
    if (phase_ == Phase::kClosed) return;
    if (ec) {
      if (phase_ == Phase::kClosing) {
        FinishClose();
      } else {
        Finish(core::Status::Error("disconnected from " + where_ + " (" + ec.message() + ")"),
               std::nullopt);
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

  void OnIdle() {
    if (!Open()) return;
    Fail("idle timeout: nothing received from " + where_ + " for " +
         Millis(options_.idle_timeout));
  }

  void OnHeartbeatTimer() {
    if (!Open()) return;
    if (Clock::now() - last_write_ >= options_.heartbeat_interval) {
      proto::Envelope heartbeat;
      heartbeat.mutable_heartbeat();
      Queue(proto::EncodeFrame(heartbeat));
    }
    Arm(heartbeat_timer_, last_write_ + options_.heartbeat_interval,
        &AgentClient::OnHeartbeatTimer);
  }

  static constexpr std::chrono::milliseconds kRetryPause{100};

  const AgentClientOptions& options_;
  const SessionFactory& make_session_;
  const std::string where_;
  asio::io_context io_;
  tcp::socket socket_;
  tcp::resolver::results_type endpoints_;
  asio::steady_timer retry_timer_;
  asio::steady_timer idle_timer_;
  asio::steady_timer heartbeat_timer_;
  asio::steady_timer linger_timer_;
  proto::FrameDecoder decoder_;
  std::array<char, 16384> read_buffer_;
  std::deque<std::string> write_queue_;
  bool writing_ = false;
  Phase phase_ = Phase::kConnecting;
  Clock::time_point connect_deadline_;
  Clock::time_point last_write_ = Clock::now();
  std::optional<core::Status> result_;
  EnvelopeHandler handler_;  // the worker's

  // Shared with the worker.
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::deque<proto::Envelope> requests_;
  bool stop_worker_ = false;
  std::thread worker_;
};

}  // namespace

core::Status RunAgentClient(const AgentClientOptions& options, const SessionFactory& make_session) {
  const std::pair<const char*, std::chrono::milliseconds> durations[] = {
      {"connect_timeout", options.connect_timeout},
      {"heartbeat_interval", options.heartbeat_interval},
      {"idle_timeout", options.idle_timeout}};
  for (const auto& [field, value] : durations) {
    if (value.count() <= 0) {
      return core::Status::Error(std::string("options.") + field + " = " + Millis(value) +
                                 ": must be > 0");
    }
  }
  if (options.port == 0) return core::Status::Error("options.port = 0: must be the coordinator's port");
  AgentClient client(options, make_session);
  return client.Run();
}

}  // namespace roverloop::agents
