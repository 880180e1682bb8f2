#include "coordinator/in_process_agents.h"

#include <future>
#include <optional>
#include <string>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>

namespace roverloop::coordinator {
namespace {

// The agent's side of one exchange: bytes in, bytes out.
std::string Answer(agents::AgentSession& session, const std::string& request) {
  proto::Envelope received;
  if (!received.ParseFromString(request)) {
    proto::Envelope bye;
    bye.mutable_goodbye()->set_reason("a request that does not parse");
    return bye.SerializeAsString();
  }
  return session.Handle(received).SerializeAsString();
}

class InProcessLink : public AgentLink {
 public:
  InProcessLink(std::shared_ptr<agents::AgentSession> session, boost::asio::thread_pool* pool)
      : session_(std::move(session)) {
    if (pool != nullptr) strand_.emplace(boost::asio::make_strand(*pool));
  }

  void Send(const proto::Envelope& request) override {
    request_kind_ = request.body_case();
    std::string bytes = request.SerializeAsString();
    if (!strand_) {
      request_ = std::move(bytes);
      return;
    }
    auto promise = std::make_shared<std::promise<std::string>>();
    answer_ = promise->get_future();
    boost::asio::post(*strand_, [session = session_, promise, bytes = std::move(bytes)] {
      promise->set_value(Answer(*session, bytes));
    });
  }

  core::StatusOr<proto::Envelope> Receive() override {
    if (closed_) return core::Status::Error("rover '" + session_->rover() + "': the link is closed");
    std::string bytes;
    if (strand_) {
      if (!answer_.valid()) return core::Status::Error("rover '" + session_->rover() + "': nothing was sent");
      bytes = answer_.get();
    } else {
      bytes = Answer(*session_, request_);
    }
    proto::Envelope answer;
    if (!answer.ParseFromString(bytes)) {
      closed_ = true;
      return core::Status::Error("rover '" + session_->rover() + "': its answer does not parse");
    }
    if (core::Status status = CheckAnswer(request_kind_, answer); !status.ok()) {
      closed_ = true;
      return core::Status::Error("rover '" + session_->rover() + "': " + status.message());
    }
    return answer;
  }

  void Close(const std::string&) override {
    if (answer_.valid()) answer_.wait();  // never leave work running on a closed link
    closed_ = true;
  }

 private:
  std::shared_ptr<agents::AgentSession> session_;
  std::optional<boost::asio::strand<boost::asio::thread_pool::executor_type>> strand_;
  proto::Envelope::BodyCase request_kind_ = proto::Envelope::BODY_NOT_SET;
  std::string request_;
  std::future<std::string> answer_;
  bool closed_ = false;
};

}  // namespace

InProcessAgents::InProcessAgents(int threads) {
  if (threads > 0) pool_ = std::make_unique<boost::asio::thread_pool>(static_cast<size_t>(threads));
}

InProcessAgents::~InProcessAgents() {
  if (pool_) pool_->join();
}

core::StatusOr<std::unique_ptr<AgentLink>> InProcessAgents::Connect(int rover, const proto::Welcome& welcome) {
  // Every rover's welcome carries the one scenario: its robot problem (travel matrices
  // over every site, for every rover) is made once, not once per agent.
  std::string scenario = welcome.scenario().SerializeAsString();
  const bool same = problem_ != nullptr && scenario == scenario_;
  core::StatusOr<std::unique_ptr<agents::AgentSession>> made =
      agents::AgentSession::Create(welcome, same ? problem_ : nullptr);
  if (!made.ok()) return made.status();
  if (!same) {
    problem_ = (*made)->problem();
    scenario_ = std::move(scenario);
  }
  std::shared_ptr<agents::AgentSession> session = std::move(made).value();
  sessions_[rover] = session;
  return std::unique_ptr<AgentLink>(std::make_unique<InProcessLink>(session, pool_.get()));
}

const agents::AgentSession* InProcessAgents::session(int rover) const {
  auto it = sessions_.find(rover);
  return it == sessions_.end() ? nullptr : it->second.get();
}

}  // namespace roverloop::coordinator
