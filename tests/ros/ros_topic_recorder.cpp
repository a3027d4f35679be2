// The ROS bridge test's subscriber (tests/ros/ros_bridge_test.sh, docs/ros.md): records what
// mimic_ros_bridge and mimic_teleop --ros publish into CSV files in --out, each row stamped
// with the wall clock at receipt (CLOCK_REALTIME, as `date +%s%N`), until SIGINT or SIGTERM.
// Writes --out/ready once the bridge's publishers (cmd_vel, the head) are connected, so that the
// test starts mimic_teleop only when nothing can be missed (mimic_teleop --ros itself waits for
// this recorder: ros_estimate.wait_for_subscriber_s). Rows are written line by line, so the
// test can watch twist.csv during a run.
//
// With --fake_base_slip S (0 < S) it is also a base: it executes the Twists on cmd_vel at S times
// their speed and turn rate (a base that slips, S < 1) and publishes its pose as
// nav_msgs/Odometry on `odom` (frame odom) every 20 ms, recorded in odom.csv.
//
//   ros_topic_recorder --out DIR --head joint_trajectory|joint_state [--fake_base_slip S]

#include <actionlib_msgs/GoalID.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <signal.h>
#include <tf2_msgs/TFMessage.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

long long WallNs() { return static_cast<long long>(ros::WallTime::now().toNSec()); }
long long StampNs(const ros::Time& t) { return static_cast<long long>(t.toNSec()); }

FILE* Open(const std::string& dir, const char* name, const char* header) {
  FILE* f = std::fopen((dir + "/" + name).c_str(), "w");
  if (!f) {
    std::perror(name);
    std::exit(2);
  }
  setvbuf(f, nullptr, _IOLBF, 0);
  std::fprintf(f, "%s\n", header);
  return f;
}

std::string Arg(int argc, char** argv, const std::string& name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (name == argv[i]) return argv[i + 1];
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "mimic_test_recorder", ros::init_options::NoSigintHandler);
  const std::string out = Arg(argc, argv, "--out", "");
  const std::string head_type = Arg(argc, argv, "--head", "joint_trajectory");
  const double slip = std::stod(Arg(argc, argv, "--fake_base_slip", "0"));
  if (out.empty()) {
    std::fprintf(stderr, "usage: ros_topic_recorder --out DIR --head TYPE\n");
    return 2;
  }
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  FILE* twist = Open(out, "twist.csv", "#wall_ns,linear_x,linear_y,linear_z,angular_x,angular_y,angular_z");
  FILE* goal = Open(out, "goal.csv", "#wall_ns,frame,x,y,z,qx,qy,qz,qw");
  FILE* cancel = Open(out, "cancel.csv", "#wall_ns,id");
  FILE* head = Open(out, "head.csv", "#wall_ns,joint0,joint1,position0,position1,time_from_start_s");
  FILE* pose = Open(out, "pose.csv", "#stamp_ns,frame,x,y,z,qx,qy,qz,qw");
  FILE* tf = Open(out, "tf.csv", "#stamp_ns,parent,child,x,y,z,qx,qy,qz,qw");
  FILE* path = Open(out, "path.csv", "#stamp_ns,frame,poses");
  FILE* map = Open(out, "map.csv", "#stamp_ns,frame,points,fields");
  FILE* diag = Open(out, "diagnostics.csv", "#stamp_ns,name,level,message");
  FILE* odom = Open(out, "odom.csv", "#wall_ns,x,y,yaw");

  // The fake base: the latest Twist, held until the next one.
  double base_v = 0.0, base_omega = 0.0, base_x = 0.0, base_y = 0.0, base_yaw = 0.0;
  long long base_last_ns = WallNs();

  ros::NodeHandle node;
  constexpr int kQueue = 100000;  // nothing may be dropped on this side
  std::vector<ros::Subscriber> bridge_subs;
  bridge_subs.push_back(node.subscribe<geometry_msgs::Twist>(
      "cmd_vel", kQueue, [&](const geometry_msgs::Twist::ConstPtr& m) {
        std::fprintf(twist, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", WallNs(), m->linear.x,
                     m->linear.y, m->linear.z, m->angular.x, m->angular.y, m->angular.z);
        base_v = m->linear.x;
        base_omega = m->angular.z;
      }));
  ros::Subscriber goal_sub = node.subscribe<geometry_msgs::PoseStamped>(
      "move_base_simple/goal", kQueue, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
        const auto& p = m->pose;
        std::fprintf(goal, "%lld,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", WallNs(),
                     m->header.frame_id.c_str(), p.position.x, p.position.y, p.position.z,
                     p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
      });
  ros::Subscriber cancel_sub = node.subscribe<actionlib_msgs::GoalID>(
      "move_base/cancel", kQueue, [&](const actionlib_msgs::GoalID::ConstPtr& m) {
        std::fprintf(cancel, "%lld,%s\n", WallNs(), m->id.c_str());
      });
  if (head_type == "joint_state") {
    bridge_subs.push_back(node.subscribe<sensor_msgs::JointState>(
        "head_controller/command", kQueue, [&](const sensor_msgs::JointState::ConstPtr& m) {
          std::fprintf(head, "%lld,%s,%s,%.17g,%.17g,\n", WallNs(), m->name.at(0).c_str(),
                       m->name.at(1).c_str(), m->position.at(0), m->position.at(1));
        }));
  } else {
    bridge_subs.push_back(node.subscribe<trajectory_msgs::JointTrajectory>(
        "head_controller/command", kQueue,
        [&](const trajectory_msgs::JointTrajectory::ConstPtr& m) {
          const auto& point = m->points.at(0);
          std::fprintf(head, "%lld,%s,%s,%.17g,%.17g,%.17g\n", WallNs(),
                       m->joint_names.at(0).c_str(), m->joint_names.at(1).c_str(),
                       point.positions.at(0), point.positions.at(1),
                       point.time_from_start.toSec());
        }));
  }
  ros::Subscriber pose_sub = node.subscribe<geometry_msgs::PoseStamped>(
      "mimic/pose", kQueue, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
        const auto& p = m->pose;
        std::fprintf(pose, "%lld,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                     StampNs(m->header.stamp), m->header.frame_id.c_str(), p.position.x,
                     p.position.y, p.position.z, p.orientation.x, p.orientation.y,
                     p.orientation.z, p.orientation.w);
      });
  // /tf and the static transforms (latched) /tf_static, in one file.
  const auto record_tf = [&](const tf2_msgs::TFMessage::ConstPtr& m) {
    for (const auto& t : m->transforms) {
      const auto& q = t.transform.rotation;
      const auto& v = t.transform.translation;
      std::fprintf(tf, "%lld,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                   StampNs(t.header.stamp), t.header.frame_id.c_str(), t.child_frame_id.c_str(),
                   v.x, v.y, v.z, q.x, q.y, q.z, q.w);
    }
  };
  ros::Subscriber tf_sub = node.subscribe<tf2_msgs::TFMessage>("/tf", kQueue, record_tf);
  ros::Subscriber tf_static_sub =
      node.subscribe<tf2_msgs::TFMessage>("/tf_static", kQueue, record_tf);
  ros::Subscriber path_sub = node.subscribe<nav_msgs::Path>(
      "mimic/path", kQueue, [&](const nav_msgs::Path::ConstPtr& m) {
        std::fprintf(path, "%lld,%s,%zu\n", StampNs(m->header.stamp),
                     m->header.frame_id.c_str(), m->poses.size());
      });
  ros::Subscriber map_sub = node.subscribe<sensor_msgs::PointCloud2>(
      "mimic/map", kQueue, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
        std::fprintf(map, "%lld,%s,%u,%zu\n", StampNs(m->header.stamp),
                     m->header.frame_id.c_str(), m->width * m->height, m->fields.size());
      });
  ros::Subscriber diag_sub = node.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", kQueue, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        for (const auto& s : m->status)
          std::fprintf(diag, "%lld,%s,%d,%s\n", StampNs(m->header.stamp), s.name.c_str(),
                       static_cast<int>(s.level), s.message.c_str());
      });

  ros::Publisher odom_pub;
  if (slip > 0.0) odom_pub = node.advertise<nav_msgs::Odometry>("odom", 100);
  constexpr long long kOdomPeriodNs = 20000000;
  const auto step_base = [&] {
    const long long now_ns = WallNs();
    if (now_ns - base_last_ns < kOdomPeriodNs) return;
    const double dt_s = (now_ns - base_last_ns) * 1e-9;
    base_last_ns = now_ns;
    base_x += slip * base_v * std::cos(base_yaw) * dt_s;
    base_y += slip * base_v * std::sin(base_yaw) * dt_s;
    base_yaw += slip * base_omega * dt_s;
    nav_msgs::Odometry o;
    o.header.stamp = ros::Time::now();
    o.header.frame_id = "odom";
    o.child_frame_id = "base_link";
    o.pose.pose.position.x = base_x;
    o.pose.pose.position.y = base_y;
    o.pose.pose.orientation.z = std::sin(base_yaw / 2.0);
    o.pose.pose.orientation.w = std::cos(base_yaw / 2.0);
    odom_pub.publish(o);
    std::fprintf(odom, "%lld,%.17g,%.17g,%.17g\n", now_ns, base_x, base_y, base_yaw);
  };

  bool ready = false;
  while (!g_stop.load() && ros::ok()) {
    ros::spinOnce();
    if (slip > 0.0) step_base();
    if (!ready) {
      bool connected = true;
      for (const auto& s : bridge_subs) connected = connected && s.getNumPublishers() > 0;
      if (slip > 0.0) connected = connected && odom_pub.getNumSubscribers() > 0;
      if (connected) {
        std::fclose(Open(out, "ready", "connected"));
        ready = true;
      }
    }
    ros::WallDuration(0.001).sleep();
  }
  ros::spinOnce();
  for (FILE* f : {twist, goal, cancel, head, pose, tf, path, map, diag, odom}) std::fclose(f);
  ros::shutdown();
  return 0;
}
