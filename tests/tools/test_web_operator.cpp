// The operator page over HTTP (docs/operator-page.md), with cpp-httplib's client against the real
// server on loopback: the page and its lack of external assets, the MJPEG stream (decodable
// JPEGs of the view's size, advancing), the status events (the health fed in), the token's
// refusals, and the emergency stop: the robot's link receives a stop at the request and no
// motion command until the resume.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <algorithm>
#include <regex>

#include "core/error.h"
#include "tests/robot/wait_helpers.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/operator_view.h"
#include "tools/teleop/web_options.h"
#include "tools/teleop/web_page.h"
#include "tests/tools/web_test_support.h"  // last: it includes httplib.h

namespace mimic::tools::teleop {
namespace {

using robot::CommandKind;
using robot::EstimateHealth;
using test::WebRig;

constexpr char kMultipartHead[] = "--mimicframe\r\nContent-Type: image/jpeg\r\nContent-Length: ";

struct Part {
  std::uint64_t seq = 0;
  std::string jpeg;
};

// Reads the first `count` parts of /stream.mjpg (then hangs up).
std::vector<Part> ReadParts(WebRig* rig, const std::string& path, int count) {
  std::string buffer;
  std::vector<Part> parts;
  httplib::Client client = rig->Client();
  client.Get(path, [&](const char* data, std::size_t size) {
    buffer.append(data, size);
    for (;;) {
      const std::size_t head = buffer.find(kMultipartHead);
      if (head == std::string::npos) return true;
      const std::size_t end = buffer.find("\r\n\r\n", head);
      if (end == std::string::npos) return true;
      const std::string header = buffer.substr(head, end - head);
      std::smatch m;
      if (!std::regex_search(header, m, std::regex("Content-Length: (\\d+)\r\nX-Frame-Seq: (\\d+)"))) {
        ADD_FAILURE() << "a part's header: " << header;
        return false;
      }
      const std::size_t length = std::stoul(m[1]);
      if (buffer.size() < end + 4 + length) return true;
      parts.push_back(Part{std::stoull(m[2]), buffer.substr(end + 4, length)});
      buffer.erase(0, end + 4 + length);
      if (static_cast<int>(parts.size()) >= count) return false;  // enough: hang up
    }
  });
  return parts;
}

// The first server-sent event of /events, parsed.
nlohmann::json FirstEvent(WebRig* rig, const std::string& path) {
  std::string buffer;
  nlohmann::json event;
  httplib::Client client = rig->Client();
  client.Get(path, [&](const char* data, std::size_t size) {
    buffer.append(data, size);
    const std::size_t end = buffer.find("\n\n");
    if (end == std::string::npos) return true;
    EXPECT_EQ(buffer.rfind("data: ", 0), 0u) << buffer;
    event = nlohmann::json::parse(buffer.substr(6, end - 6));
    return false;
  });
  return event;
}

// Waits (boundedly) until the feed has drawn a frame, so the status is there.
void WaitForFirstFrame(const WebFeed& feed) {
  WebJpeg jpeg;
  ASSERT_TRUE(feed.WaitJpeg(0, 10.0, &jpeg)) << "no frame drawn within 10 s";
}

TEST(WebOperator, ThePageIsServedWithoutExternalAssetsAndShowsTheHealth) {
  WebRig rig(test::LoopbackWebOptions());
  rig.feed.Submit(test::SyntheticWebFrame(1, EstimateHealth::kTrackingLost));
  WaitForFirstFrame(rig.feed);
  httplib::Client client = rig.Client();
  const httplib::Result page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  const std::string& html = page->body;
  EXPECT_NE(html.find("<button id=\"stop\""), std::string::npos);
  EXPECT_NE(html.find("<button id=\"resume\""), std::string::npos);
  // The health of the frame fed in, before any script has run.
  EXPECT_NE(html.find(">LOST: robot stopped<"), std::string::npos);
  EXPECT_NE(html.find("class=\"badge fault\""), std::string::npos);
  // Nothing loaded from elsewhere: no absolute URL in any src or href, no import.
  EXPECT_FALSE(std::regex_search(html, std::regex("(src|href)\\s*=\\s*[\"']?(https?:)?//")));
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("{{"), std::string::npos) << "a placeholder left unfilled";
}

TEST(WebOperator, TheStreamSendsDecodableJpegsOfTheViewAndAdvances) {
  WebRig rig(test::LoopbackWebOptions());
  rig.FeedContinuously(EstimateHealth::kTracking, 2000);
  const std::vector<Part> parts = ReadParts(&rig, "/stream.mjpg", 3);
  rig.StopFeeding();
  ASSERT_EQ(parts.size(), 3u);
  const OperatorViewRenderer renderer(OperatorViewOptions(), cv::Size(test::kWebImageWidth, test::kWebImageHeight));
  for (const Part& p : parts) {
    const cv::Mat image = cv::imdecode(std::vector<unsigned char>(p.jpeg.begin(), p.jpeg.end()), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << "part " << p.seq << " is no JPEG";
    EXPECT_EQ(image.size(), renderer.canvas_size());
  }
  EXPECT_LT(parts[0].seq, parts[1].seq);
  EXPECT_LT(parts[1].seq, parts[2].seq);
}

TEST(WebOperator, TheStatusEventsCarryTheHealthPoseAndCommands) {
  WebRig rig(test::LoopbackWebOptions());
  tools::teleop::WebFrame frame = test::SyntheticWebFrame(30, EstimateHealth::kDoubtful);
  robot::CommandDecision move;
  move.t_ns = frame.view.result.t_ns;
  move.command = robot::RobotCommand::MoveTo(0.5, 0.0, 0.15);
  move.sent = true;
  move.reason = robot::DecisionReason::kMovedLongitudinal;
  frame.sent.push_back(move);
  rig.feed.Submit(frame);
  WaitForFirstFrame(rig.feed);
  const nlohmann::json s = FirstEvent(&rig, "/events");
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["health"], "doubtful");
  EXPECT_EQ(s["health_text"], "DOUBTFUL: robot slowed");
  EXPECT_EQ(s["health_level"], "warn");
  EXPECT_EQ(s["frame"], 30);
  EXPECT_DOUBLE_EQ(s["p_WI_m"][2].get<double>(), 0.5);  // 0.5 m/s for 1 s
  EXPECT_EQ(s["map_points"], 17);
  EXPECT_EQ(s["measured"], 9);
  EXPECT_EQ(s["operator_stop"], false);
  ASSERT_EQ(s["recent_commands"].size(), 1u);
  EXPECT_EQ(s["recent_commands"][0]["kind"], "move");
  EXPECT_EQ(s["recent_commands"][0]["reason"], "moved_longitudinal");
  EXPECT_DOUBLE_EQ(s["recent_commands"][0]["x_m"].get<double>(), 0.5);
  EXPECT_EQ(s["feed"]["frames"], 1);
}

// Walks the user toward the screen through the commander, frames [from, to).
void Walk(robot::RobotCommander* commander, int from, int to) {
  for (int f = from; f < to; ++f) {
    robot::PoseInput pose;
    pose.t_ns = core::SecondsToNanoseconds(f / test::kWebFrameRate_hz);
    pose.p_WI_m = Eigen::Vector3d(0.0, 0.0, 0.5 * f / test::kWebFrameRate_hz);
    commander->OnPose(pose, 0);
  }
}

int Count(const std::vector<robot::RobotCommand>& commands, std::size_t from, CommandKind kind) {
  int n = 0;
  for (std::size_t i = from; i < commands.size(); ++i) n += commands[i].kind == kind ? 1 : 0;
  return n;
}

TEST(WebOperator, StopReachesTheRobotAtOnceAndHoldsItUntilResume) {
  WebRig rig(test::LoopbackWebOptions());
  Walk(&rig.commander, 0, 90);
  ASSERT_GT(Count(rig.link.commands(), 0, CommandKind::kMove), 1) << "the robot was moving";
  const std::size_t before = rig.link.commands().size();

  httplib::Client client = rig.Client();
  const httplib::Result stop = client.Post("/stop");
  ASSERT_TRUE(stop);
  ASSERT_EQ(stop->status, 200) << stop->body;
  EXPECT_EQ(nlohmann::json::parse(stop->body)["operator_stop"], true);
  // Before any further frame: the stop is already with the robot.
  ASSERT_EQ(rig.link.commands().size(), before + 1);
  EXPECT_EQ(rig.link.commands().back().kind, CommandKind::kStop);

  Walk(&rig.commander, 90, 210);  // 4 s of walking while stopped
  EXPECT_EQ(Count(rig.link.commands(), before, CommandKind::kMove), 0);
  EXPECT_EQ(Count(rig.link.commands(), before, CommandKind::kHead), 0);

  const httplib::Result resume = client.Post("/resume");
  ASSERT_TRUE(resume);
  ASSERT_EQ(resume->status, 200);
  EXPECT_EQ(nlohmann::json::parse(resume->body)["operator_stop"], false);
  const std::size_t resumed_at = rig.link.commands().size();
  Walk(&rig.commander, 210, 212);
  EXPECT_EQ(Count(rig.link.commands(), resumed_at, CommandKind::kMove), 1) << "moves again after resume";
}

TEST(WebOperator, AWrongOrMissingTokenIsRefusedForStopResumeAndTheStreams) {
  WebRig rig(test::LoopbackWebOptions("s3cret"));
  rig.feed.Submit(test::SyntheticWebFrame(1, EstimateHealth::kTracking));
  WaitForFirstFrame(rig.feed);
  httplib::Client client = rig.Client();
  for (const std::string path : {"/stream.mjpg", "/events", "/status.json"}) {
    for (const std::string query : {"", "?token=wrong", "?token=s3cre", "?token=s3cret0"}) {
      const httplib::Result r = client.Get(path + query);
      ASSERT_TRUE(r) << path << query;
      EXPECT_EQ(r->status, 403) << path << query;
    }
  }
  for (const std::string path : {"/stop", "/resume"}) {
    const httplib::Result r = client.Post(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << path;
    const httplib::Result wrong = client.Post(path, {{"X-Mimic-Token", "nope"}}, "", "text/plain");
    ASSERT_TRUE(wrong);
    EXPECT_EQ(wrong->status, 403) << path;
  }
  EXPECT_TRUE(rig.link.commands().empty()) << "a refused stop sent nothing";
  EXPECT_FALSE(rig.commander.operator_stopped());
  EXPECT_EQ(rig.server.requests_refused(), 3 * 4 + 2 * 2);

  // The page itself is open, but says nothing of the run without the token.
  const httplib::Result page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find(">NO DATA<"), std::string::npos);

  // With the token (header or query) everything is answered.
  const httplib::Result stop = client.Post("/stop", {{"X-Mimic-Token", "s3cret"}}, "", "text/plain");
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, 200);
  EXPECT_TRUE(rig.commander.operator_stopped());
  ASSERT_EQ(rig.link.commands().size(), 1u);
  EXPECT_EQ(rig.link.commands()[0].kind, CommandKind::kStop);
  const httplib::Result status = client.Get("/status.json?token=s3cret");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  EXPECT_EQ(nlohmann::json::parse(status->body)["operator_stop"], true);
  EXPECT_EQ(ReadParts(&rig, "/stream.mjpg?token=s3cret", 1).size(), 1u);
}

// A client that stops reading: the server's writes to it block once the socket's buffers are
// full, the feed goes on publishing, and the client then gets the latest JPEG, not the backlog.
// Every JPEG it never got is counted.
TEST(WebOperator, ASlowClientSkipsFramesAndTheyAreCounted) {
  tools::WebOptions options = test::LoopbackWebOptions();
  options.client_write_timeout_s = 60.0;  // the stalled client is not given up meanwhile
  WebRig rig(options);
  rig.feed.Submit(test::SyntheticWebFrame(0, EstimateHealth::kTracking));
  WaitForFirstFrame(rig.feed);
  // Far more than the loopback socket's buffers hold (each JPEG is tens of kB).
  constexpr int kPublished = 400;
  std::string buffer;
  std::vector<std::uint64_t> received;
  httplib::Client client = rig.Client();
  client.Get("/stream.mjpg", [&](const char* data, std::size_t size) {
    buffer.append(data, size);
    std::smatch m;
    static const std::regex kSeq("X-Frame-Seq: (\\d+)\r\n");
    while (std::regex_search(buffer, m, kSeq)) {
      received.push_back(std::stoull(m[1]));
      buffer.erase(0, m.position(0) + m.length(0));
      if (received.size() == 1) {
        // Stall: publish the rest without reading.
        for (int i = 1; i < kPublished; ++i) {
          rig.feed.Submit(test::SyntheticWebFrame(i, EstimateHealth::kTracking));
          WebJpeg jpeg;
          EXPECT_TRUE(rig.feed.WaitJpeg(static_cast<std::uint64_t>(i), 10.0, &jpeg));
        }
      }
      if (received.back() == static_cast<std::uint64_t>(kPublished)) return false;
    }
    return true;
  });
  ASSERT_FALSE(received.empty());
  EXPECT_EQ(received.front(), 1u);
  EXPECT_EQ(received.back(), static_cast<std::uint64_t>(kPublished));
  EXPECT_TRUE(std::is_sorted(received.begin(), received.end()));
  EXPECT_LT(received.size(), static_cast<std::size_t>(kPublished)) << "the stalled client skipped some";
  EXPECT_EQ(rig.feed.stats().skipped_clients, kPublished - static_cast<std::int64_t>(received.size()));
}

TEST(WebOptions, AddressesTokensAndTheConfigAreChecked) {
  WebOptions o;
  ParseWebAddress("127.0.0.1:8080", "--web", &o);
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  ParseWebAddress("[::1]:0", "--web", &o);
  EXPECT_EQ(o.host, "::1");
  EXPECT_EQ(o.port, 0);
  ParseWebAddress(":8081", "--web", &o);
  EXPECT_EQ(o.host, "127.0.0.1") << "no host: loopback";
  EXPECT_EQ(o.port, 8081);
  for (const std::string bad : {"8080", "host:", ":", "host:99999", "::1:80", "host:8o", "[::1:80"}) {
    try {
      ParseWebAddress(bad, "--web", &o);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--web " + bad, 0), 0u) << e.what();
    }
  }
  EXPECT_TRUE(IsLoopbackHost("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackHost("127.3.2.1"));
  EXPECT_TRUE(IsLoopbackHost("localhost"));
  EXPECT_TRUE(IsLoopbackHost("::1"));
  EXPECT_FALSE(IsLoopbackHost("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackHost("192.168.1.5"));

  WebOptions open;
  open.host = "127.0.0.1";
  EXPECT_EQ(ResolveWebToken(open), "") << "loopback needs no token";
  open.token = "given";
  EXPECT_EQ(ResolveWebToken(open), "given");
  WebOptions exposed;
  exposed.host = "0.0.0.0";
  const std::string a = ResolveWebToken(exposed);
  const std::string b = ResolveWebToken(exposed);
  EXPECT_EQ(a.size(), 2u * exposed.generated_token_bytes);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b) << "generated tokens differ";
  exposed.token = "given";
  EXPECT_EQ(ResolveWebToken(exposed), "given");

  WebOptions bad_fps;
  bad_fps.stream_max_fps = 0.0;
  EXPECT_THROW(Validate(bad_fps), core::Error);
  WebOptions bad_quality;
  bad_quality.jpeg_quality = 101;
  EXPECT_THROW(Validate(bad_quality), core::Error);
  WebOptions no_free_worker;
  no_free_worker.max_streams = no_free_worker.worker_threads - 1;
  EXPECT_THROW(Validate(no_free_worker), core::Error);
}

// More streams than web.max_streams are refused, and the stop is answered while the allowed
// ones hold their workers; closed streams are counted closed again.
TEST(WebOperator, StreamsBeyondTheLimitAreRefusedAndTheStopIsStillAnswered) {
  tools::WebOptions options = test::LoopbackWebOptions();
  options.worker_threads = 4;
  options.max_streams = 2;
  WebRig rig(options);
  rig.FeedContinuously(EstimateHealth::kTracking, 20000);
  std::atomic<bool> hang_up{false};
  std::vector<std::thread> viewers;
  for (int i = 0; i < 2; ++i) {
    viewers.emplace_back([&] {
      httplib::Client client = rig.Client();
      client.Get("/stream.mjpg", [&](const char*, std::size_t) { return !hang_up.load(); });
    });
  }
  ASSERT_TRUE(test::WaitFor([&] { return rig.server.streams_open() == 2; }, 10.0));
  httplib::Client client = rig.Client();
  const httplib::Result third = client.Get("/events");
  ASSERT_TRUE(third);
  EXPECT_EQ(third->status, 503);
  const httplib::Result stop = client.Post("/stop");
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, 200);
  EXPECT_TRUE(rig.commander.operator_stopped());
  hang_up.store(true);
  for (std::thread& t : viewers) t.join();
  EXPECT_TRUE(test::WaitFor([&] { return rig.server.streams_open() == 0; }, 10.0));
  rig.StopFeeding();
}

TEST(WebOptions, TheCommandLineRefusesABadWebFlagNamingIt) {
  TeleopOptions o;
  o.dataset_dir = "data";
  o.config_file = "configs/paper.yaml";
  o.out_dir = "run";
  EXPECT_EQ(CheckTeleopOptions(o, {}), "");
  o.web_token = "t";
  EXPECT_EQ(CheckTeleopOptions(o, {}).rfind("--web_token: only with --web", 0), 0u);
  o.web_address = "8080";
  EXPECT_EQ(CheckTeleopOptions(o, {}).rfind("--web 8080: ", 0), 0u) << CheckTeleopOptions(o, {});
  o.web_address = ":8080";
  EXPECT_EQ(CheckTeleopOptions(o, {}), "");
}

TEST(WebOperator, AnAddressInUseIsRefusedNamingTheFlag) {
  WebRig rig(test::LoopbackWebOptions());
  tools::WebOptions taken = test::LoopbackWebOptions();
  taken.port = rig.server.port();
  try {
    WebServer second(taken, "", &rig.feed, &rig.commander, "--web 127.0.0.1:" + std::to_string(taken.port));
    ADD_FAILURE() << "a second server bound the same port";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--web 127.0.0.1:", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace mimic::tools::teleop
