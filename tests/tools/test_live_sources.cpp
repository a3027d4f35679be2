// Live sources (tools/teleop/live_source.h, live_camera_source.h, inertial_line_source.h): the
// line format, a UDP round trip on 127.0.0.1, a serial round trip through a pseudo-terminal, a
// lossless video round trip, and the time-ordered merge. Every wait is bounded.

#include <arpa/inet.h>
#include <fcntl.h>
#include <glog/logging.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <thread>

#include "core/error.h"
#include "robot/clock.h"
#include "tests/test_data.h"
#include "tools/teleop/inertial_line_source.h"
#include "tools/teleop/live_camera_source.h"
#include "tools/teleop/live_source.h"

namespace mimic::tools {
namespace {

constexpr double kMaxWait_s = 3.0;  // every blocking call in these tests is bounded by this
constexpr double kTolerance = 0.01;

std::string What(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

// ---- The line format -------------------------------------------------------------------------

TEST(InertialLines, FormatAndParseRoundTripExactly) {
  core::InertialSample imu;
  imu.t_ns = 1403636579758555392LL;
  imu.w_S_radps = Eigen::Vector3d(-0.1234567890123456789, 1e-300, 3.0 / 7.0);
  imu.f_S_mps2 = Eigen::Vector3d(9.80665, -0.0, 1.0 / 3.0);
  ParsedInertialLine parsed;
  std::string error;
  std::string line = FormatInertialLine(imu);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  ASSERT_TRUE(ParseInertialLine(line, kTolerance, &parsed, &error)) << error;
  EXPECT_EQ(parsed.kind, ParsedInertialLine::Kind::kInertial);
  EXPECT_EQ(parsed.inertial.t_ns, imu.t_ns);
  EXPECT_EQ(parsed.inertial.w_S_radps, imu.w_S_radps);  // bit for bit
  EXPECT_EQ(parsed.inertial.f_S_mps2, imu.f_S_mps2);

  core::OrientationSample orient;
  orient.t_ns = 33333333;
  orient.q_OS = Eigen::Quaterniond(0.9691007657364524, -0.0008948734980247148, -0.24665961221012805,
                                   0.0013931097563729172);
  line = FormatOrientationLine(orient);
  line.pop_back();
  ASSERT_TRUE(ParseInertialLine(line, kTolerance, &parsed, &error)) << error;
  EXPECT_EQ(parsed.kind, ParsedInertialLine::Kind::kOrientation);
  EXPECT_EQ(parsed.orientation.t_ns, orient.t_ns);
  EXPECT_NEAR(parsed.orientation.q_OS.angularDistance(orient.q_OS), 0.0, 1e-12);
}

TEST(InertialLines, SkipsCommentsAndRecognizesEnd) {
  ParsedInertialLine parsed;
  std::string error;
  EXPECT_TRUE(ParseInertialLine("", kTolerance, &parsed, &error));
  EXPECT_EQ(parsed.kind, ParsedInertialLine::Kind::kSkip);
  EXPECT_TRUE(ParseInertialLine("# a comment", kTolerance, &parsed, &error));
  EXPECT_EQ(parsed.kind, ParsedInertialLine::Kind::kSkip);
  EXPECT_TRUE(ParseInertialLine("end\r", kTolerance, &parsed, &error));
  EXPECT_EQ(parsed.kind, ParsedInertialLine::Kind::kEnd);
}

TEST(InertialLines, RejectsMalformedLines) {
  for (const char* bad : {"imu,1,0,0,0,0,0",                 // a field short
                          "imu,1,0,0,0,0,0,9.8,7",           // a field too many
                          "imu,1.5,0,0,0,0,0,9.8",           // non-integer time
                          "imu,x,0,0,0,0,0,9.8",             // not a time
                          "imu,1,0,0,zero,0,0,9.8",          // not a number
                          "imu,1,0,0,0,0,0,9.8abc",          // trailing junk
                          "imu,1,nan,0,0,0,0,9.8",           // non-finite
                          "imu,1,0,0,0,inf,0,9.8",           // non-finite
                          "imu,1,0,0,0,0,0,1e999",           // overflow
                          "orient,1,1,0,0",                  // a component short
                          "orient,1,2,0,0,0",                // not a unit quaternion
                          "orient,1,0,0,0,0",                // zero
                          "gyro,1,0,0,0"}) {                 // unknown type
    ParsedInertialLine parsed;
    std::string error;
    EXPECT_FALSE(ParseInertialLine(bad, kTolerance, &parsed, &error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

TEST(InertialLines, UdpUrls) {
  std::string host;
  int port = -1;
  EXPECT_TRUE(ParseUdpUrl("udp://127.0.0.1:7430", &host, &port));
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 7430);
  EXPECT_FALSE(ParseUdpUrl("/dev/ttyUSB0", &host, &port));
  EXPECT_THROW(ParseUdpUrl("udp://127.0.0.1", &host, &port), core::Error);
  EXPECT_THROW(ParseUdpUrl("udp://127.0.0.1:70000", &host, &port), core::Error);
}

// ---- UDP -------------------------------------------------------------------------------------

void SendUdp(int port, const std::string& datagram) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to)),
            static_cast<ssize_t>(datagram.size()));
  close(fd);
}

// Collects samples until the source ends; fails the test on a timeout.
std::vector<core::SensorSample> Drain(LiveSensorSource* source) {
  std::vector<core::SensorSample> out;
  for (;;) {
    core::SensorSample s;
    const LiveSensorSource::Poll poll = source->NextFor(&s, kMaxWait_s);
    if (poll == LiveSensorSource::Poll::kEnd) return out;
    if (poll == LiveSensorSource::Poll::kTimeout) {
      ADD_FAILURE() << "no sample within " << kMaxWait_s << " s";
      return out;
    }
    out.push_back(std::move(s));
  }
}

// A sender-stamped UDP inertial source on a free loopback port (*port).
std::unique_ptr<LiveSensorSource> SenderStampedUdpSource(int* port) {
  InertialLineOptions o;
  o.source = "udp://127.0.0.1:0";
  o.timestamps = LiveTimestamps::kSender;
  auto producer = std::make_unique<InertialLineProducer>(o);
  *port = producer->bound_port();
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::move(producer));
  return std::make_unique<LiveSensorSource>(std::move(producers));
}

TEST(UdpInertialSource, RoundTripOnLoopbackDropsMalformedLines) {
  int port = 0;
  const std::unique_ptr<LiveSensorSource> live = SenderStampedUdpSource(&port);
  ASSERT_GT(port, 0);
  LiveSensorSource& source = *live;

  std::vector<core::InertialSample> sent;
  for (int i = 0; i < 5; ++i) {
    core::InertialSample s;
    s.t_ns = 1000000000LL + i * 5000000LL;
    s.w_S_radps = Eigen::Vector3d(0.01 * i, -0.02, 0.3);
    s.f_S_mps2 = Eigen::Vector3d(0.1, 9.81, -0.05 * i);
    sent.push_back(s);
  }
  core::OrientationSample q;
  q.t_ns = 1000000000LL + 10000000LL;
  q.q_OS = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  SendUdp(port, FormatInertialLine(sent[0]));
  SendUdp(port, FormatInertialLine(sent[1]) + FormatInertialLine(sent[2]));  // two lines, one datagram
  SendUdp(port, "imu,1010000000,0,0,nan,0,9.8,0\n");                         // line 4: malformed
  SendUdp(port, FormatOrientationLine(q));
  SendUdp(port, FormatInertialLine(sent[3]) + "# comment\n" + FormatInertialLine(sent[4]));
  SendUdp(port, kEndLine);

  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), 6u);
  std::vector<core::InertialSample> imu;
  int orientations = 0;
  for (const core::SensorSample& s : got) {
    if (const auto* i = std::get_if<core::InertialSample>(&s)) imu.push_back(*i);
    if (const auto* o2 = std::get_if<core::OrientationSample>(&s)) {
      ++orientations;
      EXPECT_EQ(o2->t_ns, q.t_ns);
      EXPECT_NEAR(o2->q_OS.angularDistance(q.q_OS), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(orientations, 1);
  ASSERT_EQ(imu.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(imu[i].t_ns, sent[i].t_ns);
    EXPECT_EQ(imu[i].w_S_radps, sent[i].w_S_radps);
    EXPECT_EQ(imu[i].f_S_mps2, sent[i].f_S_mps2);
  }
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LE(core::TimestampOf(got[i - 1]), core::TimestampOf(got[i]));
  const std::vector<LiveSourceStats> stats = source.Stats();
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_EQ(stats[0].malformed, 1);
  EXPECT_EQ(stats[0].received, 6);
  EXPECT_EQ(stats[0].delivered, 6);
  EXPECT_TRUE(stats[0].ended);
}

// Collects the text of the WARNING log lines while it lives.
class WarningCapture : public google::LogSink {
 public:
  WarningCapture() { google::AddLogSink(this); }
  ~WarningCapture() override { google::RemoveLogSink(this); }
  void send(google::LogSeverity severity, const char*, const char*, int, const google::LogMessageTime&,
            const char* message, size_t length) override {
    if (severity != google::GLOG_WARNING) return;
    std::lock_guard<std::mutex> lock(mutex_);
    text_.append(message, length).append("\n");
  }
  std::string text() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return text_;
  }

 private:
  mutable std::mutex mutex_;
  std::string text_;
};

// Issue 23: a well-formed line with an absurd reading is dropped and counted like a malformed
// one (it used to reach the estimator), and a line's bytes reach the log escaped (binary and
// terminal escape sequences used to be logged raw).
TEST(UdpInertialSource, AbsurdReadingsAreDroppedAndLinesAreLoggedEscaped) {
  int port = 0;
  const std::unique_ptr<LiveSensorSource> live = SenderStampedUdpSource(&port);
  ASSERT_GT(port, 0);
  LiveSensorSource& source = *live;
  WarningCapture warnings;

  core::InertialSample good;
  good.t_ns = 1000000000LL;
  good.f_S_mps2 = Eigen::Vector3d(0.0, 9.81, 0.0);
  SendUdp(port, FormatInertialLine(good));
  SendUdp(port, "imu,1005000000,0,0,0,1e300,9.8,0\n");   // line 2: finite but absurd
  SendUdp(port, "imu,1006000000,0,1e10,0,0,9.8,0\n");    // line 3: 1e10 rad/s
  SendUdp(port, std::string("\x1b[2J\x07imu\x01\xff,bad\n"));  // line 4: escapes and binary
  good.t_ns += 10000000LL;
  SendUdp(port, FormatInertialLine(good));
  SendUdp(port, kEndLine);

  const std::vector<core::SensorSample> got = Drain(&source);
  EXPECT_EQ(got.size(), 2u);
  const std::vector<LiveSourceStats> stats = source.Stats();
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_EQ(stats[0].malformed, 3);
  EXPECT_EQ(stats[0].delivered, 2);
  const std::string log = warnings.text();
  EXPECT_NE(log.find("line 2: specific force x 1e+300 m/s^2 is beyond the plausible"), std::string::npos) << log;
  EXPECT_NE(log.find("line 3: angular rate y 1e+10 rad/s"), std::string::npos) << log;
  EXPECT_NE(log.find("'\\x1b[2J\\x07imu\\x01\\xff,bad'"), std::string::npos) << log;
  for (const char c : log) {
    const auto byte = static_cast<unsigned char>(c);
    EXPECT_TRUE(c == '\n' || (byte >= 0x20 && byte < 0x7f)) << "raw byte " << int(byte) << " in the log";
  }
}

// Issue 23: with sender stamps, one well-formed line stamped far in the future made every later
// genuine sample "late" (3452 of 3453 dropped, exit 0). It is dropped and counted instead, and
// a stream that does starve is reported as such.
TEST(UdpInertialSource, AStampFarFromTheStreamsClockIsDroppedNotTheStream) {
  int port = 0;
  const std::unique_ptr<LiveSensorSource> live = SenderStampedUdpSource(&port);
  ASSERT_GT(port, 0);
  LiveSensorSource& source = *live;
  core::InertialSample s;
  s.f_S_mps2 = Eigen::Vector3d(0.0, 9.81, 0.0);
  s.t_ns = 1000000000LL;
  SendUdp(port, FormatInertialLine(s));
  SendUdp(port, "imu,9000000000000000000,0,0,0,0,9.8,0\n");
  SendUdp(port, "imu,-9000000000000000000,0,0,0,0,9.8,0\n");
  for (int i = 1; i <= 3; ++i) {
    s.t_ns = 1000000000LL + i * 5000000LL;
    SendUdp(port, FormatInertialLine(s));
  }
  SendUdp(port, kEndLine);
  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(core::TimestampOf(got.back()), 1015000000LL);
  const LiveSourceStats stats = source.Stats()[0];
  EXPECT_EQ(stats.off_clock, 2);
  EXPECT_EQ(stats.late, 0);
  EXPECT_EQ(stats.delivered, 4);
  EXPECT_FALSE(Starved(stats));
  LiveSourceStats starved = stats;
  starved.off_clock = stats.delivered + 1;
  EXPECT_TRUE(Starved(starved));
}

TEST(UdpInertialSource, ArrivalStampsAreMonotonicAndBetweenSendAndReceive) {
  InertialLineOptions o;
  o.source = "udp://127.0.0.1:0";
  o.timestamps = LiveTimestamps::kArrival;
  o.latency_s = 0.002;
  auto producer = std::make_unique<InertialLineProducer>(o);
  const int port = producer->bound_port();
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::move(producer));
  LiveSensorSource source(std::move(producers));
  const core::Timestamp_ns before_ns = robot::SteadyNow_ns();
  core::InertialSample s;
  for (int i = 0; i < 20; ++i) {
    s.t_ns = 42;  // ignored in arrival mode
    SendUdp(port, FormatInertialLine(s));
  }
  SendUdp(port, kEndLine);
  const std::vector<core::SensorSample> got = Drain(&source);
  const core::Timestamp_ns after_ns = robot::SteadyNow_ns();
  ASSERT_EQ(got.size(), 20u);
  const core::Timestamp_ns latency_ns = 2000000;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const core::Timestamp_ns t = core::TimestampOf(got[i]);
    EXPECT_GE(t, before_ns - latency_ns);
    EXPECT_LE(t, after_ns - latency_ns);
    if (i > 0) {
      EXPECT_GE(t, core::TimestampOf(got[i - 1]));
    }
  }
}

TEST(UdpInertialSource, BadSourcesGiveClearErrors) {
  InertialLineOptions o;
  o.source = "udp://127.0.0.1:0";
  InertialLineProducer first(o);
  o.source = "udp://127.0.0.1:" + std::to_string(first.bound_port());
  const std::string in_use = What([&] { InertialLineProducer second(o); });
  EXPECT_NE(in_use.find(o.source), std::string::npos) << in_use;
  EXPECT_NE(in_use.find("bind"), std::string::npos) << in_use;

  test::ScopedTempDir dir("live_bad_serial");
  const std::string file = dir.Join("not_a_tty");
  std::ofstream(file) << "imu,1,0,0,0,0,0,9.8\n";
  o.source = file;
  const std::string not_tty = What([&] { InertialLineProducer p(o); });
  EXPECT_NE(not_tty.find(file), std::string::npos) << not_tty;
  EXPECT_NE(not_tty.find("not a terminal"), std::string::npos) << not_tty;
  o.source = dir.Join("missing");
  EXPECT_NE(What([&] { InertialLineProducer p(o); }).find(o.source), std::string::npos);
  o.serial_baud = 12345;
  EXPECT_NE(What([&] { InertialLineProducer p(o); }).find("imu.serial_baud"), std::string::npos);
}

// ---- Serial, through a pseudo-terminal --------------------------------------------------------

TEST(SerialInertialSource, ReadsLinesFromATty) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);
  InertialLineOptions o;
  o.source = slave;
  o.timestamps = LiveTimestamps::kSender;
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<InertialLineProducer>(o));
  LiveSensorSource source(std::move(producers));
  core::InertialSample s;
  s.f_S_mps2 = Eigen::Vector3d(0.0, 9.81, 0.0);
  std::string text;
  for (int i = 0; i < 3; ++i) {
    s.t_ns = 100 + i;
    text += FormatInertialLine(s);
  }
  text += "imu,103,0,0\r\n";  // malformed, CRLF
  s.t_ns = 104;
  text += FormatInertialLine(s);
  text += kEndLine;
  // Written in two pieces, split inside a line.
  const std::size_t half = text.size() / 2 + 3;
  ASSERT_EQ(write(master, text.data(), half), static_cast<ssize_t>(half));
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(write(master, text.data() + half, text.size() - half), static_cast<ssize_t>(text.size() - half));
  const std::vector<core::SensorSample> got = Drain(&source);
  close(master);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(core::TimestampOf(got[3]), 104);
  EXPECT_EQ(std::get<core::InertialSample>(got[0]).f_S_mps2, s.f_S_mps2);
  EXPECT_EQ(source.Stats()[0].malformed, 1);
}

// ---- The camera, from a lossless video -------------------------------------------------------

constexpr int kWidth = 320;
constexpr int kHeight = 240;

std::vector<cv::Mat> WriteTestVideo(const std::string& path, int frames) {
  cv::VideoWriter writer(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30.0,
                         cv::Size(kWidth, kHeight), false);
  EXPECT_TRUE(writer.isOpened());
  std::vector<cv::Mat> images;
  cv::RNG rng(7);
  for (int i = 0; i < frames; ++i) {
    cv::Mat image(kHeight, kWidth, CV_8UC1);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    writer.write(image);
    images.push_back(image);
  }
  return images;
}

TEST(LiveCameraSource, LosslessVideoRoundTripWithTimestampsFile) {
  test::ScopedTempDir dir("live_camera_video");
  const std::string video = dir.Join("frames.avi");
  constexpr int kFrames = 12;
  const std::vector<cv::Mat> images = WriteTestVideo(video, kFrames);
  {
    std::ofstream times(dir.Join("frames.timestamps.csv"));
    times << "#timestamp [ns]\n";
    for (int i = 0; i < kFrames; ++i) times << 5000000000LL + i * 33333333LL << "\n";
  }
  LiveCameraOptions o;
  o.source = video;
  o.timestamps = LiveTimestamps::kSender;  // the timestamps file beside the video
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<LiveCameraProducer>(o, cv::Size(kWidth, kHeight)));
  LiveSensorSource source(std::move(producers));
  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const core::CameraFrame& f = std::get<core::CameraFrame>(got[i]);
    EXPECT_EQ(f.t_ns, 5000000000LL + i * 33333333LL);
    ASSERT_EQ(f.image.type(), CV_8UC1);
    ASSERT_EQ(f.image.size(), cv::Size(kWidth, kHeight));
    EXPECT_EQ(cv::norm(f.image, images[i], cv::NORM_INF), 0.0) << "frame " << i;
  }
}

TEST(LiveCameraSource, ArrivalStampsIncrease) {
  test::ScopedTempDir dir("live_camera_arrival");
  const std::string video = dir.Join("frames.avi");
  WriteTestVideo(video, 6);
  LiveCameraOptions o;
  o.source = video;
  o.latency_s = 0.03;
  o.pace_file = false;  // as fast as it decodes: no timed test
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<LiveCameraProducer>(o, cv::Size(kWidth, kHeight)));
  const core::Timestamp_ns before_ns = robot::SteadyNow_ns();
  LiveSensorSource source(std::move(producers));
  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), 6u);
  EXPECT_GE(core::TimestampOf(got[0]), before_ns - 30000000);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_GT(core::TimestampOf(got[i]), core::TimestampOf(got[i - 1]));
}

TEST(LiveCameraSource, WrongSizeOrMissingSourceNamesIt) {
  test::ScopedTempDir dir("live_camera_bad");
  const std::string video = dir.Join("frames.avi");
  WriteTestVideo(video, 2);
  LiveCameraOptions o;
  o.source = video;
  const std::string size = What([&] { LiveCameraProducer p(o, cv::Size(640, 480)); });
  EXPECT_NE(size.find(video), std::string::npos) << size;
  EXPECT_NE(size.find("320x240"), std::string::npos) << size;
  EXPECT_NE(size.find("640x480"), std::string::npos) << size;
  o.source = dir.Join("missing.avi");
  EXPECT_NE(What([&] { LiveCameraProducer p(o, cv::Size(kWidth, kHeight)); }).find(o.source), std::string::npos);
  o.source = video;
  o.timestamps = LiveTimestamps::kSender;
  o.timestamps_file = dir.Join("times.csv");
  std::ofstream(o.timestamps_file) << "0\n10\n10\n";
  const std::string times = What([&] { LiveCameraProducer p(o, cv::Size(kWidth, kHeight)); });
  EXPECT_NE(times.find(o.timestamps_file + ":3:"), std::string::npos) << times;
}

// ---- The merge -------------------------------------------------------------------------------

// Pushes a fixed list of samples, each after a given wall delay.
class ScriptedProducer final : public LiveProducer {
 public:
  struct Step {
    core::SensorSample sample;
    double delay_s = 0.0;
    std::string error;
  };
  ScriptedProducer(std::string name, std::vector<Step> steps, bool camera)
      : name_(std::move(name)), steps_(std::move(steps)), camera_(camera) {}
  std::string name() const override { return name_; }
  LiveTimestamps timestamps() const override { return LiveTimestamps::kSender; }
  core::Timestamp_ns latency_ns() const override { return 0; }
  bool is_camera() const override { return camera_; }
  bool block_when_full() const override { return true; }
  void Run(SampleSink* sink) override {
    for (const Step& step : steps_) {
      if (step.delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(step.delay_s));
      if (sink->stopping()) return;
      if (!step.error.empty()) {
        sink->PushError(step.error);
        continue;
      }
      sink->MarkArrival();
      if (!sink->Push(step.sample)) return;
      sink->Commit();
    }
  }

 private:
  std::string name_;
  std::vector<Step> steps_;
  bool camera_;
};

core::SensorSample Frame(core::Timestamp_ns t) {
  core::CameraFrame f;
  f.t_ns = t;
  f.image = cv::Mat(2, 2, CV_8UC1, cv::Scalar(0));
  return f;
}
core::SensorSample Imu(core::Timestamp_ns t) {
  core::InertialSample s;
  s.t_ns = t;
  return s;
}
core::SensorSample Orient(core::Timestamp_ns t) {
  core::OrientationSample s;
  s.t_ns = t;
  return s;
}

TEST(LiveSensorSource, MergesInTimeOrderWithSensorStreamTies) {
  // The camera has every frame at once (a video file); the inertial sender trickles in.
  std::vector<ScriptedProducer::Step> camera, inertial;
  for (int i = 0; i < 4; ++i) camera.push_back({Frame(i * 30), 0.0, ""});
  for (int t = 0; t <= 100; t += 10) {
    inertial.push_back({Imu(t), 0.001, ""});
    if (t % 30 == 0) inertial.push_back({Orient(t), 0.0, ""});
  }
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<ScriptedProducer>("camera", camera, true));
  producers.push_back(std::make_unique<ScriptedProducer>("imu", inertial, false));
  LiveMergeOptions options;
  options.max_hold_s = kMaxWait_s;  // never released by the clock in this test
  LiveSensorSource source(std::move(producers), options);
  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), camera.size() + inertial.size());
  for (std::size_t i = 1; i < got.size(); ++i) {
    const core::Timestamp_ns a = core::TimestampOf(got[i - 1]);
    const core::Timestamp_ns b = core::TimestampOf(got[i]);
    ASSERT_LE(a, b) << i;
    if (a == b) {
      EXPECT_LT(TieRank(got[i - 1]), TieRank(got[i])) << "at t = " << a;
    }
  }
  for (const LiveSourceStats& s : source.Stats()) EXPECT_EQ(s.late, 0) << s.name;
}

TEST(LiveSensorSource, ASilentSourceHoldsOnlyUntilTheStartupWait) {
  std::vector<ScriptedProducer::Step> camera = {{Frame(0), 0.0, ""}, {Frame(30), 0.0, ""}};
  std::vector<ScriptedProducer::Step> silent = {{Imu(0), 0.2, ""}};  // turns up late (after 0.2 s)
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<ScriptedProducer>("camera", camera, true));
  producers.push_back(std::make_unique<ScriptedProducer>("imu", silent, false));
  LiveMergeOptions options;
  options.startup_wait_s = 0.01;
  options.max_hold_s = 0.01;
  LiveSensorSource source(std::move(producers), options);
  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), 2u);  // the inertial sample at t = 0 came after the frame at 30: late
  EXPECT_TRUE(std::holds_alternative<core::CameraFrame>(got[0]));
  const std::vector<LiveSourceStats> stats = source.Stats();
  EXPECT_EQ(stats[1].late, 1);
}

TEST(LiveSensorSource, ASourceThatKeepsDeliveringHoldsAFileReadFarAhead) {
  // A video file (sender stamps) read at once, ahead of a real-time inertial sender: the
  // frames wait for the inertial samples before them however long that takes in all, since
  // the sender is never silent for max_hold_s (each gap is 1/20 of it).
  constexpr int kImuSamples = 60;
  constexpr double kImuGap_s = 0.005;
  std::vector<ScriptedProducer::Step> camera = {{Frame(0), 0.0, ""}, {Frame(30), 0.0, ""}, {Frame(59), 0.0, ""}};
  std::vector<ScriptedProducer::Step> imu;
  for (int i = 0; i < kImuSamples; ++i) imu.push_back({Imu(i), kImuGap_s, ""});
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<ScriptedProducer>("camera", camera, true));
  producers.push_back(std::make_unique<ScriptedProducer>("imu", imu, false));
  LiveMergeOptions options;
  options.max_hold_s = 20 * kImuGap_s;  // well below the sender's whole 0.3 s
  LiveSensorSource source(std::move(producers), options);
  const std::vector<core::SensorSample> got = Drain(&source);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kImuSamples + 3));
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_LE(core::TimestampOf(got[i - 1]), core::TimestampOf(got[i])) << "sample " << i;
  }
  for (const LiveSourceStats& s : source.Stats()) EXPECT_EQ(s.late, 0) << s.name;
}

TEST(LiveSensorSource, ProducerErrorsAreThrownInTheirPlace) {
  std::vector<ScriptedProducer::Step> steps = {
      {Imu(1), 0.0, ""}, {core::SensorSample(), 0.0, "imu: something broke"}, {Imu(2), 0.0, ""}};
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<ScriptedProducer>("imu", steps, false));
  LiveSensorSource source(std::move(producers));
  core::SensorSample s;
  ASSERT_EQ(source.NextFor(&s, kMaxWait_s), LiveSensorSource::Poll::kSample);
  EXPECT_EQ(core::TimestampOf(s), 1);
  EXPECT_NE(What([&] { source.NextFor(&s, kMaxWait_s); }).find("something broke"), std::string::npos);
  ASSERT_EQ(source.NextFor(&s, kMaxWait_s), LiveSensorSource::Poll::kSample);
  EXPECT_EQ(core::TimestampOf(s), 2);
}

TEST(LiveSensorSource, StopEndsABlockedNext) {
  InertialLineOptions o;
  o.source = "udp://127.0.0.1:0";
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<InertialLineProducer>(o));
  LiveSensorSource source(std::move(producers));
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    source.Stop();
  });
  core::SensorSample s;
  EXPECT_EQ(source.NextFor(&s, kMaxWait_s), LiveSensorSource::Poll::kEnd);
  stopper.join();
}

}  // namespace
}  // namespace mimic::tools
