// The teleoperation loop (tools/teleop/teleop_loop.h, pipeline.h) against truth: on a shortened
// paper_robot every decision in commands.csv obeys the policy and every move sent goes where
// the user really was; lost tracking stops the robot; the estimator's verdicts map onto the
// policy's; paced replay releases no sample early and a stop request ends its wait; the command
// line refuses what it cannot do, naming the flag.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "core/dataset.h"
#include "core/trajectory.h"
#include "robot/clock.h"
#include "robot/command_check.h"
#include "robot/command_log.h"
#include "robot/recording_robot_link.h"
#include "tests/error_of.h"
#include "tests/robot/wait_helpers.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/app_config.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/paced_source.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"
#include "tools/teleop/teleop_loop.h"

namespace mimic::tools::teleop {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kConfig[] = "configs/paper.yaml";
// A sent move's target against the user's true displacement at that frame: the filter's
// position error on paper_robot (docs/teleop.md: ATE rmse 0.036 m, max 0.12 m).
constexpr double kMaxTargetError_m = 0.15;

TeleopOptions OptionsFor(const std::string& dataset, const std::string& out) {
  TeleopOptions o;
  o.dataset_dir = dataset;
  o.config_file = kConfig;
  o.out_dir = out;
  o.loop.progress_every_frames = 0;
  return o;
}

// The ground truth position of I at t (the nearest sample).
Eigen::Vector3d TruthAt(const core::Dataset& dataset, core::Timestamp_ns t_ns) {
  return test::GroundTruthPoseAt(dataset, t_ns).p_RB;
}

TEST(TeleopReplay, EveryCommandOnAShortPaperRobotObeysThePolicyAndFollowsTheUser) {
  test::ScopedTempDir dir("teleop_commands");
  const std::string dataset_dir = test::SimulateInto(test::ShortPaperRobot(10.0), dir.Join("data"));
  const std::string run_dir = dir.Join("run");  // 10 s: duration_s below
  TeleopOutcome outcome;
  const RunFolder run = RunTeleop(OptionsFor(dataset_dir, run_dir), nullptr, {}, &outcome);
  WriteRunFolderAtomically(run_dir, run);
  ASSERT_TRUE(fs::exists(run_dir + "/commands.csv"));
  EXPECT_FALSE(fs::exists(run_dir + ".partial"));

  const AppConfig config = LoadAppConfig(kConfig);
  EXPECT_THAT(robot::CheckCommandsCsv(run_dir + "/commands.csv", config.robot),
              ::testing::IsEmpty());

  const core::Dataset dataset = core::LoadDataset(dataset_dir);
  const std::vector<robot::CommandDecision> decisions =
      robot::ReadCommandsCsv(run_dir + "/commands.csv");
  // Truth: the user walked 2 m backward over 0-9 s (at most about 0.45 m per move period), so
  // the robot was sent backward in at least 5 steps, at most one per move period, and the head
  // about every 0.53 s.
  int moves = 0, heads = 0;
  for (const robot::CommandDecision& d : decisions) {
    if (!d.sent) continue;
    if (d.command.kind == robot::CommandKind::kMove) {
      ++moves;
      const Eigen::Vector2d truth = robot::MoveTargetOf(TruthAt(dataset, d.t_ns));
      EXPECT_LT((Eigen::Vector2d(d.command.x_m, d.command.y_m) - truth).norm(), kMaxTargetError_m)
          << "move at " << d.t_ns;
      EXPECT_LT(d.command.x_m, 0.0) << "backward";
    }
    if (d.command.kind == robot::CommandKind::kHead) ++heads;
  }
  const double duration_s = 10.0;
  EXPECT_GE(moves, 5);
  EXPECT_LE(moves, static_cast<int>(duration_s / config.robot.move_period_s) + 1);
  EXPECT_GE(heads, static_cast<int>(duration_s / config.robot.head_period_s) - 1);
  EXPECT_LE(heads, static_cast<int>(duration_s / config.robot.head_period_s) + 1);
  EXPECT_EQ(outcome.moves_sent, moves);
  EXPECT_EQ(outcome.heads_sent, heads);
  // The run ends with the shutdown stop, and nothing else stopped the robot.
  ASSERT_FALSE(decisions.empty());
  EXPECT_EQ(decisions.back().command.kind, robot::CommandKind::kStop);
  EXPECT_EQ(decisions.back().reason, robot::DecisionReason::kShutdown);
  EXPECT_EQ(outcome.stops_sent, 1);
  EXPECT_EQ(outcome.frames, static_cast<int>(dataset.frames.size()));
  EXPECT_EQ(outcome.lost_frames, 0);
  EXPECT_EQ(outcome.ended, LoopEnd::kEndOfData);
  EXPECT_GT(outcome.frame_to_queued.count, 0);
}

// Blanks every camera image from `blank_from_ns` on: vision then matches nothing.
class BlankingSource final : public core::SensorSource {
 public:
  BlankingSource(core::SensorSource* inner, core::Timestamp_ns blank_from_ns)
      : inner_(inner), blank_from_ns_(blank_from_ns) {}
  bool Next(core::SensorSample* out) override {
    if (!inner_->Next(out)) return false;
    if (auto* frame = std::get_if<core::CameraFrame>(out); frame && frame->t_ns >= blank_from_ns_) {
      frame->image.setTo(0);
    }
    return true;
  }

 private:
  core::SensorSource* inner_;
  core::Timestamp_ns blank_from_ns_;
};

TEST(TeleopLoop, LostTrackingStopsTheRobotOnceAndSuppressesEverythingAfter) {
  test::ScopedTempDir dir("teleop_lost");
  const std::string dataset_dir = test::SimulateInto(test::ShortPaperRobot(4.0), dir.Join("data"));
  const AppConfig config = LoadAppConfig(kConfig);
  const core::Dataset dataset = core::LoadDataset(dataset_dir);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(dataset.camera);
  core::SensorStream stream = core::SensorStream::FromDataset(dataset);
  const core::Timestamp_ns blank_from_ns = dataset.frames[dataset.frames.size() / 2].t_ns;
  BlankingSource source(&stream, blank_from_ns);
  backend::Estimator estimator(config.filter, config.frontend, *camera, config.filter.q_IS);
  robot::RecordingRobotLink link(robot::PolicyCommandLimits(config.robot));
  robot::RobotCommander commander(config.robot, &link, nullptr);
  TeleopLoopOptions options;
  options.progress_every_frames = 0;
  RunFolder run;
  const TeleopOutcome outcome =
      RunTeleopLoop(options, &source, &estimator, &commander, &link, nullptr, {}, &run);

  EXPECT_THAT(robot::CheckCommands(run.commands, config.robot), ::testing::IsEmpty());
  // One stop for the loss, lost_after_unmatched_frames frames after the images went blank.
  int stops = 0;
  core::Timestamp_ns stop_t_ns = 0;
  for (const robot::CommandDecision& d : run.commands) {
    if (d.command.kind == robot::CommandKind::kStop && d.reason == robot::DecisionReason::kTrackingLost) {
      ++stops;
      stop_t_ns = d.t_ns;
    }
    if (d.t_ns > stop_t_ns && stop_t_ns > 0 && d.reason != robot::DecisionReason::kShutdown) {
      EXPECT_FALSE(d.sent) << "sent while lost at " << d.t_ns;
      EXPECT_EQ(d.reason, robot::DecisionReason::kTrackingLost);
    }
  }
  EXPECT_EQ(stops, 1);
  const int blank_frames = static_cast<int>(dataset.frames.size() - dataset.frames.size() / 2);
  EXPECT_EQ(outcome.lost_frames, blank_frames - options.lost_after_unmatched_frames + 1);
  const auto first_blank = std::find_if(dataset.frames.begin(), dataset.frames.end(),
                                        [&](const auto& f) { return f.t_ns >= blank_from_ns; });
  EXPECT_EQ(stop_t_ns, (first_blank + options.lost_after_unmatched_frames - 1)->t_ns);
  // The link got that stop (and the shutdown's).
  ASSERT_GE(link.commands().size(), 2u);
  EXPECT_EQ(link.commands().back().kind, robot::CommandKind::kStop);
  EXPECT_TRUE(link.shut_down());
}

TEST(TeleopLoop, TheEstimatorsVerdictsMapOntoThePolicysFaults) {
  TeleopLoopOptions options;
  backend::FrameResult r;
  r.bootstrapped = true;
  EXPECT_EQ(HealthOf(r, 0, options), robot::EstimateHealth::kTracking);
  EXPECT_EQ(HealthOf(r, options.lost_after_unmatched_frames - 1, options),
            robot::EstimateHealth::kTracking);
  EXPECT_EQ(HealthOf(r, options.lost_after_unmatched_frames, options),
            robot::EstimateHealth::kTrackingLost);
  r.health.status = backend::HealthStatus::kNonFiniteCovariance;
  EXPECT_EQ(HealthOf(r, 0, options), robot::EstimateHealth::kFilterUnhealthy);
  r.health.status = backend::HealthStatus::kOk;
  r.bootstrapped = false;  // waiting for the known features: no state (issue 22)
  EXPECT_EQ(HealthOf(r, 0, options), robot::EstimateHealth::kWaitingForKnownFeatures);
  r.bootstrapped = true;
  r.bootstrap_stage = backend::BootstrapStage::kProbation;  // not verified yet: held
  EXPECT_EQ(HealthOf(r, 0, options), robot::EstimateHealth::kVerifyingBootstrap);
  EXPECT_EQ(HealthOf(r, 0, options, backend::smoother::ConsistencyLevel::kDoubtful),
            robot::EstimateHealth::kVerifyingBootstrap);
  EXPECT_EQ(HealthOf(r, 0, options, backend::smoother::ConsistencyLevel::kInconsistent),
            robot::EstimateHealth::kInconsistent);
  EXPECT_EQ(HealthOf(r, options.lost_after_unmatched_frames, options),
            robot::EstimateHealth::kTrackingLost);
  r.bootstrap_stage = backend::BootstrapStage::kVerified;
  EXPECT_EQ(HealthOf(r, 0, options), robot::EstimateHealth::kTracking);
  options.lost_after_unmatched_frames = 0;  // inertial only: never "lost" for want of matches
  EXPECT_EQ(HealthOf(r, 1000, options), robot::EstimateHealth::kTracking);
}

// Inertial samples at the given times.
class ListSource final : public core::SensorSource {
 public:
  explicit ListSource(std::vector<core::Timestamp_ns> times) : times_(std::move(times)) {}
  bool Next(core::SensorSample* out) override {
    if (next_ >= times_.size()) return false;
    core::InertialSample s;
    s.t_ns = times_[next_++];
    *out = s;
    return true;
  }

 private:
  std::vector<core::Timestamp_ns> times_;
  std::size_t next_ = 0;
};

TEST(PacedSource, ReleasesNoSampleBeforeItsTime) {
  const core::Timestamp_ns t0_ns = 1000000000000;  // the data's own epoch, far from the clock's
  const std::vector<core::Timestamp_ns> offsets_ns = {0, 20000000, 25000000, 60000000, 100000000};
  std::vector<core::Timestamp_ns> times;
  for (core::Timestamp_ns o : offsets_ns) times.push_back(t0_ns + o);
  ListSource inner(times);
  PacedSource paced(&inner, nullptr);
  core::SensorSample s;
  ASSERT_TRUE(paced.Next(&s));
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  for (std::size_t i = 1; i < offsets_ns.size(); ++i) {
    ASSERT_TRUE(paced.Next(&s));
    EXPECT_EQ(core::TimestampOf(s), times[i]);
    EXPECT_GE(robot::SteadyNow_ns() - start_ns, offsets_ns[i]) << "sample " << i << " early";
  }
  EXPECT_FALSE(paced.Next(&s));
  EXPECT_EQ(paced.released(), static_cast<std::int64_t>(offsets_ns.size()));
}

TEST(PacedSource, AStopRequestEndsTheWait) {
  const core::Timestamp_ns hour_ns = 3600LL * 1000000000LL;
  ListSource inner({0, hour_ns});
  std::atomic<bool> stop{false};
  PacedSource paced(&inner, &stop);
  core::SensorSample s;
  ASSERT_TRUE(paced.Next(&s));
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop.store(true);
  });
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  EXPECT_FALSE(paced.Next(&s));
  stopper.join();
  EXPECT_LT(test::SecondsSince(start_ns), test::kMaxWait_s);
}

TEST(TeleopOptionsCheck, NamesTheRobotAndRealtimeProblemsAndTheMissingInput) {
  auto check = [](const std::function<void(TeleopOptions*)>& set) {
    TeleopOptions o;
    o.dataset_dir = "d";
    o.config_file = "c";
    o.out_dir = "o";
    set(&o);
    return CheckTeleopOptions(o, LiveFlagsGiven{});
  };
  EXPECT_EQ(check([](TeleopOptions* o) {
              o->realtime = true;
              o->robot_address = "tcp://127.0.0.1:7420";
            }),
            "");
  EXPECT_THAT(check([](TeleopOptions* o) { o->robot_address = "127.0.0.1"; }), HasSubstr("--robot"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->robot_address = "tcp://127.0.0.1:0"; }),
              HasSubstr("--robot tcp://127.0.0.1:0: needs the robot's port"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->loop.progress_every_frames = -1; }),
              HasSubstr("--progress_every"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->camera = "0"; }), HasSubstr("--camera"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->imu = "udp://127.0.0.1:5000"; }), HasSubstr("--imu"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->headless = true; }), HasSubstr("--headless"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->dataset_dir.clear(); }), HasSubstr("--dataset"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->config_file.clear(); }), HasSubstr("--config"));
  EXPECT_THAT(check([](TeleopOptions* o) { o->out_dir.clear(); }), HasSubstr("--out"));
  EXPECT_THAT(check([](TeleopOptions* o) {
                o->use_inertial = false;
                o->use_vision = false;
              }),
              HasSubstr("--no-inertial and --no-vision"));
}

// Issue 23: an --out that cannot be written is found before the first frame (it used to be
// found after the whole run, a --realtime --robot session included), and the check leaves
// nothing behind.
TEST(RunOutput, AnUnwritableOutIsFoundBeforeTheRun) {
  test::ScopedTempDir dir("run_output_writable");
  // /proc refuses new folders even to root, whatever a permission check says.
  const std::string in_proc = "/proc/mimic_no_such_folder/run";
  EXPECT_THAT(test::ErrorOf([&] { CheckOutputFolder(in_proc); }), HasSubstr(in_proc + ": cannot write"));
  const std::string file = dir.Join("a_file");
  std::ofstream(file) << "x";
  const std::string under_file = file + "/run";
  EXPECT_THAT(test::ErrorOf([&] { CheckOutputFolder(under_file); }), HasSubstr("is not a folder"));
  const std::string fine = dir.Join("new/nested/run");
  EXPECT_NO_THROW(CheckOutputFolder(fine));
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir.path())) left.push_back(entry.path().filename());
  EXPECT_EQ(left, std::vector<std::string>{"a_file"});
}

}  // namespace
}  // namespace mimic::tools::teleop
