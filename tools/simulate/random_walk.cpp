#include "tools/simulate/random_walk.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tools/simulate/random_scenario.h"

namespace mimic::tools::simulate {

namespace {

// Straight body paths are checked at points this far apart.
constexpr double kPathStep_m = 0.05;
// A drawn yaw is kept within this many turns of zero (the scenario allows +-2), choosing
// the other way round when a turn would wind it further.
constexpr double kMaxWinding_rad = 3.0 * M_PI;
// Actions that do not fit before the end (or find no free target), in a row, before the walk
// ends: a short look usually still fits after a long excursion did not.
constexpr int kMaxMisfits = 4;


// The angle in (-pi, pi].
double Wrap(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// The body at one waypoint.
struct Stance {
  double t_s = 0.0;
  Eigen::Vector2d q = Eigen::Vector2d::Zero();  // the body axis (x, z) in W
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
};

enum class Action { kLook, kWalk, kAway, kMarker };

class Walker {
 public:
  Walker(const RandomWalkRanges& r, const SceneOptions& scene, double camera_rate_hz, std::uint64_t seed)
      : r_(r), scene_(scene), rate_hz_(camera_rate_hz), rng_(seed) {}

  RandomWalk Run();

 private:
  bool Free(const Eigen::Vector2d& q) const;
  bool PathFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  double YawToScreen(const Eigen::Vector2d& q) const {
    const Eigen::Vector3d& s = scene_.screen.center_W_m;
    return std::atan2(s.x() - q.x(), s.z() - q.y());
  }
  // The representation of `target` nearest to `current`, unless that winds too far.
  static double Nearest(double current, double target) {
    double r = current + Wrap(target - current);
    if (std::abs(r) > kMaxWinding_rad) r -= std::copysign(2.0 * M_PI, r);
    return r;
  }
  // Appends a move from the last stance to `to` (its t_s set here) and a pause.
  void MoveTo(std::vector<Stance>* plan, Stance to, double pause_s);
  bool DrawTarget(const Eigen::Vector2d& from, Eigen::Vector2d* q);
  Action ChooseAction(int away_left, int markers_left);
  // Each appends to `plan`; false when no free target was found (the plan is then unusable).
  bool Look(std::vector<Stance>* plan);
  bool Walk(std::vector<Stance>* plan);
  bool Away(std::vector<Stance>* plan);
  bool Marker(std::vector<Stance>* plan, double* event_t_s);

  const RandomWalkRanges& r_;
  const SceneOptions& scene_;
  double rate_hz_;
  Rng rng_;
  MotionOptions motion_;  // the default gait and mount
  Eigen::Vector2d start_q_ = Eigen::Vector2d::Zero();
};

bool Walker::Free(const Eigen::Vector2d& q) const {
  const double c = r_.wall_clearance_m;
  const RoomOptions& room = scene_.room;
  if (q.x() < room.min_W_m.x() + c || q.x() > room.max_W_m.x() - c || q.y() < room.min_W_m.z() + c ||
      q.y() > room.max_W_m.z() - c) {
    return false;
  }
  if ((q - start_q_).norm() > r_.max_distance_m) return false;
  for (const BoxOptions& box : scene_.boxes) {
    const Eigen::Vector3d center = 0.5 * (box.min_W_m + box.max_W_m);
    const Eigen::Vector3d half = 0.5 * (box.max_W_m - box.min_W_m);
    const Eigen::Vector3d p_L = Eigen::AngleAxisd(-box.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                (Eigen::Vector3d(q.x(), center.y(), q.y()) - center);
    if (std::abs(p_L.x()) < half.x() + c && std::abs(p_L.z()) < half.z() + c) return false;
  }
  return true;
}

bool Walker::PathFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kPathStep_m)));
  for (int i = 0; i <= steps; ++i) {
    if (!Free(a + (b - a) * (static_cast<double>(i) / steps))) return false;
  }
  return true;
}

void Walker::MoveTo(std::vector<Stance>* plan, Stance to, double pause_s) {
  const Stance& from = plan->back();
  const double turn = std::max(std::abs(to.yaw_rad - from.yaw_rad), std::abs(to.pitch_rad - from.pitch_rad));
  const double move_s = std::max({r_.min_move_s, (to.q - from.q).norm() / DrawIn(rng_, r_.walk_speed_mps),
                                  turn / DrawIn(rng_, r_.turn_rate_radps)});
  to.t_s = from.t_s + move_s;
  plan->push_back(to);
  if (pause_s > 0.0) {
    to.t_s += pause_s;
    plan->push_back(to);
  }
}

bool Walker::DrawTarget(const Eigen::Vector2d& from, Eigen::Vector2d* q) {
  const RoomOptions& room = scene_.room;
  for (int attempt = 0; attempt < r_.max_target_attempts; ++attempt) {
    const Eigen::Vector2d c(rng_.Uniform(room.min_W_m.x(), room.max_W_m.x()),
                            rng_.Uniform(room.min_W_m.z(), room.max_W_m.z()));
    if (Free(c) && PathFree(from, c)) {
      *q = c;
      return true;
    }
  }
  return false;
}

Action Walker::ChooseAction(int away_left, int markers_left) {
  const double away = away_left > 0 ? r_.away_weight : 0.0;
  const double marker = markers_left > 0 ? r_.marker_weight : 0.0;
  double u = rng_.Uniform(0.0, r_.look_weight + r_.walk_weight + away + marker);
  if ((u -= r_.look_weight) < 0.0) return Action::kLook;
  if ((u -= r_.walk_weight) < 0.0) return Action::kWalk;
  if ((u -= away) < 0.0) return Action::kAway;
  return marker > 0.0 ? Action::kMarker : Action::kWalk;
}

bool Walker::Look(std::vector<Stance>* plan) {
  Stance to = plan->back();
  to.yaw_rad = Nearest(to.yaw_rad, YawToScreen(to.q) + DrawIn(rng_, r_.head_turn_rad));
  to.pitch_rad = DrawIn(rng_, r_.pitch_rad);
  MoveTo(plan, to, DrawIn(rng_, r_.pause_s));
  return true;
}

bool Walker::Walk(std::vector<Stance>* plan) {
  Stance to = plan->back();
  if (!DrawTarget(to.q, &to.q)) return false;
  to.yaw_rad = Nearest(to.yaw_rad, YawToScreen(to.q) + DrawIn(rng_, r_.head_turn_rad));
  to.pitch_rad = DrawIn(rng_, r_.pitch_rad);
  MoveTo(plan, to, DrawIn(rng_, r_.pause_s));
  return true;
}

// Turn the back on the screen, walk about the room facing away for the drawn time, turn back.
bool Walker::Away(std::vector<Stance>* plan) {
  const double away_s = DrawIn(rng_, r_.away_s);
  Stance to = plan->back();
  to.yaw_rad = Nearest(to.yaw_rad, YawToScreen(to.q) + M_PI + DrawIn(rng_, r_.away_spread_rad));
  to.pitch_rad = DrawIn(rng_, r_.pitch_rad);
  MoveTo(plan, to, 0.0);
  const double turned_at_s = plan->back().t_s;
  while (true) {
    std::vector<Stance> leg{plan->back()};
    Stance next = leg.back();
    if (!DrawTarget(next.q, &next.q)) break;
    next.yaw_rad = Nearest(next.yaw_rad, YawToScreen(next.q) + M_PI + DrawIn(rng_, r_.away_spread_rad));
    next.pitch_rad = DrawIn(rng_, r_.pitch_rad);
    MoveTo(&leg, next, 0.0);
    if (leg.back().t_s > turned_at_s + away_s) break;
    plan->push_back(leg.back());
  }
  Stance still = plan->back();
  if (turned_at_s + away_s > still.t_s) {
    still.t_s = turned_at_s + away_s;
    plan->push_back(still);
  }
  to = plan->back();
  to.yaw_rad = Nearest(to.yaw_rad, YawToScreen(to.q) + DrawIn(rng_, r_.head_turn_rad));
  to.pitch_rad = DrawIn(rng_, r_.pitch_rad);
  MoveTo(plan, to, DrawIn(rng_, r_.pause_s));
  return true;
}

// Walk to a spot and stand still on it; the marker event is half-way through the stand.
bool Walker::Marker(std::vector<Stance>* plan, double* event_t_s) {
  Stance to = plan->back();
  if (!DrawTarget(to.q, &to.q)) return false;
  to.yaw_rad = Nearest(to.yaw_rad, YawToScreen(to.q) + DrawIn(rng_, r_.head_turn_rad));
  to.pitch_rad = DrawIn(rng_, r_.pitch_rad);
  const double hold_s = DrawIn(rng_, r_.marker_hold_s);
  MoveTo(plan, to, hold_s);
  *event_t_s = plan->back().t_s - 0.5 * hold_s;
  return true;
}

RandomWalk Walker::Run() {
  RandomWalk walk;
  walk.duration_s = DrawIn(rng_, r_.duration_s);
  int away_left = DrawCount(rng_, r_.away_count);
  int markers_left = DrawCount(rng_, r_.marker_count);
  // The start: the interface at W's origin facing the screen (I = W), standing still.
  start_q_ = Eigen::Vector2d(-motion_.p_BI_m.x(), -motion_.p_BI_m.z());
  std::vector<Stance> plan{Stance{0.0, start_q_, 0.0, 0.0}};
  Stance hold = plan.back();
  hold.t_s = std::min(DrawIn(rng_, r_.bootstrap_hold_s), walk.duration_s);
  if (hold.t_s > 0.0) plan.push_back(hold);

  // An action that would end after duration_s is dropped; after kMaxMisfits such in a row
  // the user stands still to the end.
  std::vector<double> event_times_s;
  for (int misfits = 0; misfits < kMaxMisfits;) {
    std::vector<Stance> next = plan;
    double event_t_s = -1.0;
    const Action action = ChooseAction(away_left, markers_left);
    bool ok = false;
    switch (action) {
      case Action::kLook: ok = Look(&next); break;
      case Action::kWalk: ok = Walk(&next); break;
      case Action::kAway: ok = Away(&next); break;
      case Action::kMarker: ok = Marker(&next, &event_t_s); break;
    }
    if (!ok || next.back().t_s > walk.duration_s) {
      ++misfits;
      continue;
    }
    misfits = 0;
    plan = std::move(next);
    if (action == Action::kAway) --away_left;
    if (action == Action::kMarker) {
      --markers_left;
      event_times_s.push_back(event_t_s);
    }
  }
  if (plan.back().t_s < walk.duration_s) {
    Stance end = plan.back();
    end.t_s = walk.duration_s;
    plan.push_back(end);
  }

  walk.motion = motion_;
  for (const Stance& s : plan) {
    WaypointOptions w;
    w.t_s = s.t_s;
    w.x_m = s.q.x();
    w.z_m = s.q.y();
    w.yaw_rad = s.yaw_rad;
    w.pitch_rad = s.pitch_rad;
    w.stop = true;
    walk.motion.waypoints.push_back(w);
  }
  // A floor marker under the interface at each event (the body stands still there, so the
  // interface is at the body axis plus the mount turned by the yaw).
  for (size_t i = 0; i < event_times_s.size(); ++i) {
    const int frame = static_cast<int>(std::ceil(event_times_s[i] * rate_hz_));
    auto it = std::find_if(plan.begin(), plan.end(), [&](const Stance& s) { return s.t_s >= event_times_s[i]; });
    const Stance& at = *it;  // the stand's end: the same place as its start
    const Eigen::Vector3d p_WI = Eigen::Vector3d(at.q.x(), 0.0, at.q.y()) +
                                 Eigen::AngleAxisd(at.yaw_rad, Eigen::Vector3d::UnitY()) * motion_.p_BI_m;
    const int id = static_cast<int>(i) + 1;
    walk.markers.map.floor_markers.push_back(core::FloorMarker{id, p_WI.x(), p_WI.z()});
    walk.markers.events.push_back(MarkerEventOptions{frame, id});
  }
  return walk;
}

}  // namespace

RandomWalk DrawWalk(const RandomWalkRanges& ranges, const SceneOptions& scene, double camera_rate_hz,
                    std::uint64_t rng_seed) {
  Walker walker(ranges, scene, camera_rate_hz, rng_seed);
  return walker.Run();
}

}  // namespace mimic::tools::simulate
