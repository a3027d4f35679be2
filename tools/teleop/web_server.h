#pragma once
// The operator page's HTTP server (docs/operator-page.md), on cpp-httplib (Debian's libcpp-httplib-dev):
//   GET  /             the page (tools/teleop/web_page.h), open to anyone who can connect
//   GET  /stream.mjpg  the live operator view, multipart/x-mixed-replace JPEGs    (token)
//   GET  /events       the status as server-sent events, every web.status_period_s (token)
//   GET  /status.json  the status once                                          (token)
//   POST /stop         the emergency stop: the robot gets a stop now and the policy's
//                      commands are withheld until /resume (RobotCommander)      (token)
//   POST /resume       the policy's commands go out again                         (token)
// "(token)": when a token is set, the request must carry it (query ?token=, or the header
// X-Mimic-Token), else 403. Its own threads (web.worker_threads) serve the requests; nothing
// here runs on the estimator's thread. Streams beyond web.max_streams are refused (503), so
// that the stop is always answered at once.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "robot/robot_commander.h"
#include "tools/teleop/web_feed.h"
#include "tools/teleop/web_options.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace mimic::tools::teleop {

class WebServer {
 public:
  // Binds options.host:options.port (0: a free port) and starts serving. `token`: what the
  // guarded requests must carry ("" : nothing). `feed` and `commander` must outlive the server.
  // Throws core::Error naming `flag` when the address cannot be bound.
  WebServer(const WebOptions& options, std::string token, WebFeed* feed,
            robot::RobotCommander* commander, const std::string& flag);
  ~WebServer();  // Stop()
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Ends every stream and stops the server. Idempotent.
  void Stop();

  int port() const { return port_; }
  // The status as /status.json serves it: the feed's, the stop's state, the feed's counts.
  nlohmann::json Status() const;
  std::int64_t requests_refused() const { return refused_.load(); }
  // Streams (/stream.mjpg and /events) opened so far, and open now.
  std::int64_t streams_opened() const { return streams_opened_.load(); }
  std::int64_t streams_open() const { return streams_open_.load(); }

 private:
  bool Authorized(const httplib::Request& request) const;
  // False (and a 403 in *response) when the request lacks the token.
  bool Guard(const httplib::Request& request, httplib::Response* response);
  // False (and a 503) when web.max_streams streams are open already; else counts this one
  // open (its releaser counts it closed).
  bool Admit(httplib::Response* response);
  void ServeStream(httplib::Response* response);
  void ServeEvents(httplib::Response* response);
  void ServeAction(bool stop, httplib::Response* response);
  // Waits at most one status period; false when the server is stopping.
  bool WaitPeriod();
  bool stopping() const;

  const WebOptions options_;
  const std::string token_;
  WebFeed* feed_;
  robot::RobotCommander* commander_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::atomic<std::int64_t> refused_{0};
  std::atomic<std::int64_t> streams_opened_{0};
  std::atomic<std::int64_t> streams_open_{0};
  mutable std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace mimic::tools::teleop
