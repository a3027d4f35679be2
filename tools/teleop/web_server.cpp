#include "tools/teleop/web_server.h"

#include <glog/logging.h>

#include <chrono>

#include "core/error.h"
#include "tools/teleop/web_page.h"
// Last: it brings <resolv.h>, whose macro _res breaks Eigen's headers read after it.
#include <httplib.h>

namespace mimic::tools::teleop {

namespace {

constexpr char kBoundary[] = "mimicframe";
constexpr char kTokenHeader[] = "X-Mimic-Token";
constexpr char kTokenParam[] = "token";
constexpr int kForbidden = 403;
constexpr int kUnavailable = 503;

// Compares in time independent of where the strings differ (a token must not be guessable by
// timing the refusals).
bool SameToken(const std::string& given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char difference = 0;
  for (std::size_t i = 0; i < token.size(); ++i) {
    difference |= static_cast<unsigned char>(given[i] ^ token[i]);
  }
  return difference == 0;
}

void SetJson(const nlohmann::json& body, httplib::Response* response) {
  response->set_header("Cache-Control", "no-store");
  response->set_content(body.dump(), "application/json");
}

std::pair<time_t, time_t> SecondsAndMicroseconds(double s) {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::duration<double>(s));
  return {static_cast<time_t>(us.count() / 1000000), static_cast<time_t>(us.count() % 1000000)};
}

}  // namespace

WebServer::WebServer(const WebOptions& options, std::string token, WebFeed* feed,
                     robot::RobotCommander* commander, const std::string& flag)
    : options_(options), token_(std::move(token)), feed_(feed), commander_(commander),
      server_(std::make_unique<httplib::Server>()) {
  const std::size_t workers = static_cast<std::size_t>(options_.worker_threads);
  server_->new_task_queue = [workers] { return new httplib::ThreadPool(workers); };
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which would let a second
  // mimic_teleop bind the same port and take half of the operators' connections.
  server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // One request per connection: an idle keep-alive connection would hold a worker for seconds,
  // which the stop button may need.
  server_->set_keep_alive_max_count(1);
  const auto [sec, usec] = SecondsAndMicroseconds(options_.client_write_timeout_s);
  server_->set_write_timeout(sec, usec);

  server_->Get("/", [this](const httplib::Request& request, httplib::Response& response) {
    const bool authorized = Authorized(request);
    response.set_header("Cache-Control", "no-store");
    response.set_content(OperatorPage(authorized ? feed_->Status() : nlohmann::json(),
                                      authorized && commander_->operator_stopped(),
                                      options_.status_period_s),
                         "text/html; charset=utf-8");
  });
  server_->Get("/stream.mjpg", [this](const httplib::Request& request, httplib::Response& response) {
    if (Guard(request, &response) && Admit(&response)) ServeStream(&response);
  });
  server_->Get("/events", [this](const httplib::Request& request, httplib::Response& response) {
    if (Guard(request, &response) && Admit(&response)) ServeEvents(&response);
  });
  server_->Get("/status.json", [this](const httplib::Request& request, httplib::Response& response) {
    if (Guard(request, &response)) SetJson(Status(), &response);
  });
  server_->Post("/stop", [this](const httplib::Request& request, httplib::Response& response) {
    if (Guard(request, &response)) ServeAction(/*stop=*/true, &response);
  });
  server_->Post("/resume", [this](const httplib::Request& request, httplib::Response& response) {
    if (Guard(request, &response)) ServeAction(/*stop=*/false, &response);
  });

  if (options_.port == 0) {
    port_ = server_->bind_to_any_port(options_.host);
  } else {
    port_ = server_->bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ < 0) {
    throw core::Error(flag + ": cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
                      " (address in use, or not one of this machine's)");
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // httplib's stop() does nothing before the loop runs: wait for it, so Stop() always ends it.
  while (!server_->is_running()) std::this_thread::yield();
}

WebServer::~WebServer() { Stop(); }

void WebServer::Stop() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (!thread_.joinable()) return;
  server_->stop();  // the streams see stopping_ within a period and end; then the workers join
  thread_.join();
}

bool WebServer::stopping() const {
  std::lock_guard<std::mutex> lock(stop_mutex_);
  return stopping_;
}

bool WebServer::Authorized(const httplib::Request& request) const {
  if (token_.empty()) return true;
  if (request.has_header(kTokenHeader) && SameToken(request.get_header_value(kTokenHeader), token_)) {
    return true;
  }
  return request.has_param(kTokenParam) && SameToken(request.get_param_value(kTokenParam), token_);
}

bool WebServer::Guard(const httplib::Request& request, httplib::Response* response) {
  if (Authorized(request)) return true;
  refused_.fetch_add(1);
  LOG(WARNING) << "operator page: " << request.method << " " << request.path << " from "
               << request.remote_addr << " refused: missing or wrong token";
  response->status = kForbidden;
  SetJson({{"error", "missing or wrong token (give ?token= or the X-Mimic-Token header)"}}, response);
  return false;
}

bool WebServer::Admit(httplib::Response* response) {
  // Counted here, on the handler's thread, so that two requests at once cannot both pass.
  if (streams_open_.fetch_add(1) < options_.max_streams) return true;
  streams_open_.fetch_sub(1);
  response->status = kUnavailable;
  SetJson({{"error", "too many streams open (web.max_streams " + std::to_string(options_.max_streams) +
                         "): close a page"}},
          response);
  return false;
}

bool WebServer::WaitPeriod() {
  std::unique_lock<std::mutex> lock(stop_mutex_);
  return !stop_cv_.wait_for(lock, std::chrono::duration<double>(options_.status_period_s),
                            [this] { return stopping_; });
}

nlohmann::json WebServer::Status() const {
  nlohmann::json status = feed_->Status();
  if (!status.is_object()) status = nlohmann::json::object();
  status["operator_stop"] = commander_->operator_stopped();
  const WebFeedStats s = feed_->stats();
  status["feed"] = {{"frames", s.frames},
                    {"dropped_queue", s.dropped_queue},
                    {"drawn", s.drawn},
                    {"encoded", s.encoded},
                    {"skipped_rate", s.skipped_rate},
                    {"skipped_clients", s.skipped_clients},
                    {"encode_ms_mean", s.encode_ms_mean},
                    {"encode_ms_max", s.encode_ms_max}};
  status["requests_refused"] = refused_.load();
  status["streams_open"] = streams_open_.load();
  return status;
}

void WebServer::ServeStream(httplib::Response* response) {
  response->set_header("Cache-Control", "no-store");
  auto last_seq = std::make_shared<std::uint64_t>(0);
  streams_opened_.fetch_add(1);
  response->set_chunked_content_provider(
      std::string("multipart/x-mixed-replace; boundary=") + kBoundary,
      [this, last_seq](std::size_t /*offset*/, httplib::DataSink& sink) {
        WebJpeg jpeg;
        // Waits for the next JPEG a period at a time, so a stopping server ends the stream.
        while (!feed_->WaitJpeg(*last_seq, options_.status_period_s, &jpeg)) {
          if (feed_->closed() || stopping()) {
            // The run is over: the closing boundary, so the client sees a finished stream.
            const std::string end = std::string("--") + kBoundary + "--\r\n";
            if (sink.write(end.data(), end.size())) sink.done();
            return true;
          }
        }
        // Those published since this client's last one never reach it: it is slower.
        if (*last_seq != 0 && jpeg.seq > *last_seq + 1) {
          feed_->CountSkipped(static_cast<std::int64_t>(jpeg.seq - *last_seq - 1));
        }
        *last_seq = jpeg.seq;
        const std::string head = std::string("--") + kBoundary +
                                 "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                                 std::to_string(jpeg.bytes->size()) + "\r\nX-Frame-Seq: " +
                                 std::to_string(jpeg.seq) + "\r\n\r\n";
        return sink.write(head.data(), head.size()) &&
               sink.write(jpeg.bytes->data(), jpeg.bytes->size()) && sink.write("\r\n", 2);
      },
      [this](bool /*success*/) { streams_open_.fetch_sub(1); });
}

void WebServer::ServeEvents(httplib::Response* response) {
  response->set_header("Cache-Control", "no-store");
  streams_opened_.fetch_add(1);
  response->set_chunked_content_provider(
      "text/event-stream",
      [this](std::size_t offset, httplib::DataSink& sink) {
        // The first event at once, then one a period.
        if (offset > 0 && !WaitPeriod()) return false;
        const std::string event = "data: " + Status().dump() + "\n\n";
        return sink.write(event.data(), event.size());
      },
      [this](bool /*success*/) { streams_open_.fetch_sub(1); });
}

void WebServer::ServeAction(bool stop, httplib::Response* response) {
  const bool changed = stop ? commander_->EngageOperatorStop() : commander_->ReleaseOperatorStop();
  LOG(WARNING) << "operator page: " << (stop ? "stop" : "resume")
               << (changed ? "" : " (no change: already so, or the run is over)");
  SetJson({{"operator_stop", commander_->operator_stopped()}, {"changed", changed}}, response);
}

}  // namespace mimic::tools::teleop
