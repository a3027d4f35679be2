// The operator page in a real browser: Debian's headless Chromium loads it from the server on
// loopback, runs its script (the status events fill in the health, the feed's counts and the
// commands, which only the script writes), and takes a screenshot, kept in
// build/tests/artifacts/operator_page.png. Skipped, saying so, where Chromium is not installed
// (scripts/setup.sh installs it). About 10-20 s: in the default run, with the label `browser`
// (instead of `tools`; ctest -L browser runs it alone).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "tests/child_process.h"
#include "tests/robot/wait_helpers.h"
#include "tests/test_data.h"
#include "tests/tools/web_test_support.h"  // last: it includes httplib.h

namespace mimic::tools::teleop {
namespace {

namespace fs = std::filesystem;
using robot::EstimateHealth;

constexpr char kChromium[] = "/usr/bin/chromium";
constexpr double kChromiumMaxWait_s = 90.0;  // a loaded 2-core machine: Chromium's start is slow
// The page's virtual time after its load: its script has run and the first events arrived.
constexpr char kVirtualTimeBudget_ms[] = "3000";

constexpr int kMaxFedFrames = 20000;  // the feeder's bound; the test stops it long before

// The flags Chromium needs here: root, no GPU, and no attempt to reach the internet.
std::vector<std::string> ChromiumArgs(const std::string& profile_dir) {
  return {"--headless",          "--no-sandbox",          "--disable-gpu",
          "--disable-quic",      "--no-first-run",        "--disable-background-networking",
          "--disable-component-update", "--disable-sync", "--user-data-dir=" + profile_dir,
          std::string("--virtual-time-budget=") + kVirtualTimeBudget_ms};
}

// A server fed frames whose health is lost, with one move among the commands.
struct BrowserRig {
  BrowserRig() : rig(Options()) {
    WebFrame frame = test::SyntheticWebFrame(45, EstimateHealth::kTrackingLost);
    robot::CommandDecision move;
    move.t_ns = frame.view.result.t_ns;
    move.command = robot::RobotCommand::MoveTo(0.75, -0.25, 0.3);
    move.sent = true;
    move.reason = robot::DecisionReason::kMovedLateral;
    frame.sent.push_back(move);
    rig.feed.Submit(frame);
    WebJpeg jpeg;
    EXPECT_TRUE(rig.feed.WaitJpeg(0, 10.0, &jpeg));
    // More frames for the live view (a multipart image shows a part once the next begins).
    // The same frame again (its move is listed once: the copies send nothing).
    rig.FeedContinuously([](int) { return test::SyntheticWebFrame(45, EstimateHealth::kTrackingLost); },
                         kMaxFedFrames);
  }
  static WebOptions Options() {
    WebOptions o = test::LoopbackWebOptions();
    // Longer than the virtual time budget, so the page does not call the status stale.
    o.status_period_s = 1.0;
    return o;
  }
  std::string Url() const { return "http://127.0.0.1:" + std::to_string(rig.server.port()) + "/"; }

  // Chromium keeps the page's streams open; once both are, the server stops, the network goes
  // idle and Chromium finishes (dump or screenshot). False when they never opened.
  bool StopOnceTheStreamsOpened() {
    if (!test::WaitFor([this] { return rig.server.streams_opened() >= 2; }, kChromiumMaxWait_s)) return false;
    // The first event is sent on connect; let the page take it before the server goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rig.StopFeeding();
    rig.feed.Close();
    rig.server.Stop();
    return true;
  }

  test::WebRig rig;
};

std::string ReadAll(int fd) {
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof(buffer))) > 0;) out.append(buffer, static_cast<std::size_t>(n));
  return out;
}

// The text of the element with `id` in a dumped DOM ("" when absent).
std::string ElementText(const std::string& dom, const std::string& id) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("id=\"" + id + "\"[^>]*>([\\s\\S]*?)</(span|td|ol)>"))) return "";
  return m[1];
}

class WebBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kChromium)) {
      GTEST_SKIP() << "Chromium is not installed (" << kChromium
                   << "): bash scripts/setup.sh installs Debian's chromium";
    }
  }
  test::ScopedTempDir dir_{"web_browser"};
};

TEST_F(WebBrowser, ThePageLoadsAndItsScriptShowsTheHealthAndTheCommands) {
  BrowserRig browser;
  std::vector<std::string> args = ChromiumArgs(dir_.Join("profile"));
  args.push_back("--dump-dom");
  args.push_back(browser.Url());
  test::ChildProcess chromium(kChromium, args, dir_.Join("chromium.log"), /*capture_stdout=*/true);
  ASSERT_TRUE(chromium.started());
  std::string dom;
  std::thread reader([&] { dom = ReadAll(chromium.stdout_fd()); });
  const bool opened = browser.StopOnceTheStreamsOpened();
  const int status = chromium.Wait(kChromiumMaxWait_s);
  reader.join();
  ASSERT_TRUE(opened) << "the page never opened its streams; chromium.log: " << dir_.Join("chromium.log");
  ASSERT_EQ(status, 0) << "chromium did not finish";
  EXPECT_EQ(ElementText(dom, "health"), "LOST: robot stopped") << dom;
  EXPECT_NE(dom.find("id=\"health\" class=\"badge fault\""), std::string::npos);
  // Written by the script only (the served page has "-" there): the events arrived.
  EXPECT_NE(ElementText(dom, "feed").find(" sent, "), std::string::npos) << ElementText(dom, "feed");
  EXPECT_EQ(ElementText(dom, "estop"), "robot under the policy");
  const std::string commands = ElementText(dom, "commands");
  EXPECT_NE(commands.find("move (0.75, -0.25) m @ 0.30 m/s [moved_lateral]"), std::string::npos) << commands;
  EXPECT_EQ(ElementText(dom, "pose"), "(0.000, 0.000, 0.750) m");
}

TEST_F(WebBrowser, AScreenshotOfThePageIsKept) {
  BrowserRig browser;
  const fs::path artifacts = fs::path(test::BinaryPath("")).parent_path().parent_path() / "tests" / "artifacts";
  fs::create_directories(artifacts);
  const std::string png = (artifacts / "operator_page.png").string();
  fs::remove(png);
  std::vector<std::string> args = ChromiumArgs(dir_.Join("profile"));
  args.push_back("--window-size=1500,820");
  args.push_back("--screenshot=" + png);
  args.push_back(browser.Url());
  test::ChildProcess chromium(kChromium, args, dir_.Join("chromium.log"));
  ASSERT_TRUE(chromium.started());
  ASSERT_TRUE(browser.StopOnceTheStreamsOpened());
  ASSERT_EQ(chromium.Wait(kChromiumMaxWait_s), 0);
  const cv::Mat shot = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty()) << png;
  EXPECT_EQ(shot.cols, 1500);
  EXPECT_EQ(shot.rows, 820);
  // The STOP button's red (#d32f2f) is on it: the page was drawn, not an error page.
  cv::Mat red;
  cv::inRange(shot, cv::Scalar(0x20, 0x1f, 0xc3), cv::Scalar(0x3e, 0x3f, 0xe3), red);
  EXPECT_GT(cv::countNonZero(red), 1000) << png;
}

}  // namespace
}  // namespace mimic::tools::teleop
