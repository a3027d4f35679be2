#include "tools/simulate/scenario_writer.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {

constexpr int kMaxDigits = 17;  // enough for any double to read back exactly
// Numbers of this magnitude are written without an exponent (30, not 3e+01).
constexpr double kPlainMin = 1e-4;
constexpr double kPlainMax = 1e15;

// The shortest %g form that reads back to the same double (without an exponent where %g
// would use one only to save digits).
std::string Num(double x) {
  char buffer[32];
  const bool plain = std::abs(x) >= kPlainMin && std::abs(x) < kPlainMax;
  for (int digits = 1; digits <= kMaxDigits; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) == x && (!plain || std::strchr(buffer, 'e') == nullptr)) break;
  }
  return buffer;
}

std::string Deg(double rad) { return Num(rad / kRadiansPerDegree); }

std::string Vec(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

void WriteCamera(std::ostream& out, const core::CameraCalibration& c) {
  out << "camera:\n"
      << "  camera_model: pinhole\n"
      << "  resolution: [" << c.width_px << ", " << c.height_px << "]\n"
      << "  intrinsics: " << Vec(Eigen::Vector4d(c.fu_px, c.fv_px, c.cu_px, c.cv_px)) << "\n";
  switch (c.distortion) {
    case core::DistortionModel::kRadialTangential:
      out << "  distortion_model: radial-tangential\n  distortion_coefficients: " << Vec(c.radtan) << "\n";
      break;
    case core::DistortionModel::kDavisonRadial:
      out << "  distortion_model: davison-radial\n  distortion_coefficients: [" << Num(c.kd1_per_px2) << "]\n";
      break;
    case core::DistortionModel::kNone:
      out << "  distortion_model: none\n";
      break;
  }
  out << "  rate_hz: " << Num(c.rate_hz) << "\n";
  if (c.exposure_s != 0.0) out << "  exposure_s: " << Num(c.exposure_s) << "\n";
  if (c.noise_sigma_grey != 0.0) out << "  noise_sigma_grey: " << Num(c.noise_sigma_grey) << "\n";
}

void WriteRender(std::ostream& out, const RenderOptions& r) {
  out << "render:\n"
      << "  samples_per_pixel: " << r.samples_per_pixel << "\n"
      << "  exposure_s: " << Num(r.exposure_s) << "\n"
      << "  blur_max_step_px: " << Num(r.blur_max_step_px) << "\n"
      << "  blur_max_subframes: " << r.blur_max_subframes << "\n"
      << "  noise_sigma_grey: " << Num(r.noise_sigma_grey) << "\n";
}

void WriteScene(std::ostream& out, const SceneOptions& s) {
  const TextureOptions& t = s.texture;
  const LightingOptions& l = s.lighting;
  const ScreenOptions& sc = s.screen;
  out << "scene:\n"
      << "  room:\n"
      << "    min_m: " << Vec(s.room.min_W_m) << "\n"
      << "    max_m: " << Vec(s.room.max_W_m) << "\n"
      << "  texture:\n"
      << "    texel_m: " << Num(t.texel_m) << "\n"
      << "    background_grey_min: " << Num(t.background_grey_min) << "\n"
      << "    background_grey_max: " << Num(t.background_grey_max) << "\n"
      << "    grey_min: " << Num(t.grey_min) << "\n"
      << "    grey_max: " << Num(t.grey_max) << "\n"
      << "    rectangles_per_m2: " << Num(t.rectangles_per_m2) << "\n"
      << "    rectangle_min_m: " << Num(t.rectangle_min_m) << "\n"
      << "    rectangle_max_m: " << Num(t.rectangle_max_m) << "\n"
      << "    discs_per_m2: " << Num(t.discs_per_m2) << "\n"
      << "    disc_min_radius_m: " << Num(t.disc_min_radius_m) << "\n"
      << "    disc_max_radius_m: " << Num(t.disc_max_radius_m) << "\n"
      << "    checkers_per_m2: " << Num(t.checkers_per_m2) << "\n"
      << "    checker_cells: " << t.checker_cells << "\n"
      << "    checker_cell_min_m: " << Num(t.checker_cell_min_m) << "\n"
      << "    checker_cell_max_m: " << Num(t.checker_cell_max_m) << "\n"
      << "  lighting:\n"
      << "    ambient: " << Num(l.ambient) << "\n"
      << "    diffuse: " << Num(l.diffuse) << "\n"
      << "    direction_W: " << Vec(l.direction_W) << "\n"
      << "  screen:\n"
      << "    center_m: " << Vec(sc.center_W_m) << "\n"
      << "    width_m: " << Num(sc.width_m) << "\n"
      << "    height_m: " << Num(sc.height_m) << "\n"
      << "    bezel_m: " << Num(sc.bezel_m) << "\n"
      << "    screen_grey: " << Num(sc.screen_grey) << "\n"
      << "    bezel_grey: " << Num(sc.bezel_grey) << "\n"
      << "    edge_softness_m: " << Num(sc.edge_softness_m) << "\n";
  if (s.boxes.empty()) return;
  out << "  boxes:\n";
  for (const BoxOptions& b : s.boxes) {
    out << "    - {name: " << b.name << ", min_m: " << Vec(b.min_W_m) << ", max_m: " << Vec(b.max_W_m)
        << ", yaw_deg: " << Deg(b.yaw_rad) << ", textured: " << (b.textured ? "true" : "false")
        << ", grey: " << Num(b.grey) << "}\n";
  }
}

void WriteInertialUnit(std::ostream& out, const InertialUnitOptions& u, const GroundTruthOptions& g) {
  const OrientationSensorOptions& o = u.orientation;
  const ImuOptions& m = u.imu;
  out << "inertial_unit:\n"
      << "  q_IS_wxyz: " << Vec(Eigen::Vector4d(u.q_IS.w(), u.q_IS.x(), u.q_IS.y(), u.q_IS.z())) << "\n"
      << "  orientation:\n"
      << "    rate_hz: " << Num(o.rate_hz) << "\n"
      << "    yaw_offset_O_deg: " << Deg(o.yaw_offset_O_rad) << "\n"
      << "    pitch_roll_noise_deg: " << Deg(o.pitch_roll_noise_rad) << "\n"
      << "    yaw_noise_deg: " << Deg(o.yaw_noise_rad) << "\n"
      << "    resolution_deg: " << Deg(o.resolution_rad) << "\n"
      << "  imu:\n"
      << "    rate_hz: " << Num(m.rate_hz) << "\n"
      << "    gyroscope_noise_density: " << Num(m.gyroscope_noise_density) << "\n"
      << "    gyroscope_random_walk: " << Num(m.gyroscope_random_walk) << "\n"
      << "    accelerometer_noise_density: " << Num(m.accelerometer_noise_density) << "\n"
      << "    accelerometer_random_walk: " << Num(m.accelerometer_random_walk) << "\n"
      << "    initial_gyro_bias_radps: " << Vec(m.initial_gyro_bias_S_radps) << "\n"
      << "    initial_accel_bias_mps2: " << Vec(m.initial_accel_bias_S_mps2) << "\n"
      << "ground_truth:\n"
      << "  rate_hz: " << Num(g.rate_hz) << "\n";
}

void WriteMotion(std::ostream& out, const MotionOptions& m) {
  const GaitOptions& g = m.gait;
  out << "motion:\n"
      << "  p_BI_m: " << Vec(m.p_BI_m) << "\n"
      << "  gait:\n"
      << "    step_frequency_hz: " << Num(g.step_frequency_hz) << "\n"
      << "    bob_amplitude_m: " << Num(g.bob_amplitude_m) << "\n"
      << "    sway_amplitude_m: " << Num(g.sway_amplitude_m) << "\n"
      << "    roll_amplitude_deg: " << Deg(g.roll_amplitude_rad) << "\n"
      << "    half_amplitude_speed_mps: " << Num(g.half_amplitude_speed_mps) << "\n"
      << "  waypoints:\n";
  for (const WaypointOptions& w : m.waypoints) {
    out << "    - {t_s: " << Num(w.t_s) << ", x_m: " << Num(w.x_m) << ", y_m: " << Num(w.y_m)
        << ", z_m: " << Num(w.z_m) << ", yaw_deg: " << Deg(w.yaw_rad) << ", pitch_deg: " << Deg(w.pitch_rad)
        << ", roll_deg: " << Deg(w.roll_rad) << ", stop: " << (w.stop ? "true" : "false") << "}\n";
  }
}

void WriteMarkers(std::ostream& out, const MarkerOptions& m) {
  out << "markers:\n  max_offset_m: " << Num(m.max_offset_m) << "\n";
  if (!m.map.floor_markers.empty()) {
    out << "  floor_markers:\n";
    for (const core::FloorMarker& f : m.map.floor_markers) {
      out << "    - {id: " << f.id << ", x_m: " << Num(f.x_W_m) << ", z_m: " << Num(f.z_W_m) << "}\n";
    }
  }
  if (!m.events.empty()) {
    out << "  events:\n";
    for (const MarkerEventOptions& e : m.events) {
      out << "    - {frame: " << e.frame << ", marker_id: " << e.marker_id << "}\n";
    }
  }
  if (!m.map.objects.empty()) {
    out << "  known_objects:\n";
    for (const core::KnownObject& k : m.map.objects) {
      out << "    - {name: " << k.name << ", position_m: " << Vec(k.p_W_m) << "}\n";
    }
  }
}

void WriteGaps(std::ostream& out, const char* key, const std::vector<TimeGapOptions>& gaps) {
  if (gaps.empty()) return;
  out << "    " << key << ":\n";
  for (const TimeGapOptions& g : gaps) {
    out << "      - {start_s: " << Num(g.start_s) << ", duration_s: " << Num(g.duration_s) << "}\n";
  }
}

// The fault scenes: only the sections that are on, so that a file without them stays so.
void WriteSceneFaults(std::ostream& out, const FaultOptions& f) {
  if (f.occluder.enabled()) {
    out << "  occluder:\n"
        << "    size_m: " << Vec(f.occluder.size_m) << "\n"
        << "    waypoints:\n";
    for (const OccluderWaypointOptions& w : f.occluder.waypoints) {
      out << "      - {t_s: " << Num(w.t_s) << ", x_m: " << Num(w.x_m) << ", z_m: " << Num(w.z_m)
          << ", yaw_deg: " << Deg(w.yaw_rad) << ", stop: " << (w.stop ? "true" : "false") << "}\n";
    }
  }
  const LightChangeOptions& l = f.image.light_change;
  if (l.enabled()) {
    out << "  light_change:\n"
        << "    start_s: " << Num(l.start_s) << "\n"
        << "    ramp_s: " << Num(l.ramp_s) << "\n"
        << "    hold_s: " << Num(l.hold_s) << "\n"
        << "    level: " << Num(l.level) << "\n";
  }
  const ExposureStepOptions& e = f.image.exposure_step;
  if (e.enabled()) {
    out << "  exposure_step:\n"
        << "    t_s: " << Num(e.t_s) << "\n"
        << "    gain: " << Num(e.gain) << "\n";
  }
  const LensCoverOptions& c = f.image.lens_cover;
  if (c.enabled()) {
    out << "  lens_cover:\n"
        << "    start_s: " << Num(c.start_s) << "\n"
        << "    duration_s: " << Num(c.duration_s) << "\n"
        << "    transmission: " << Num(c.transmission) << "\n";
  }
  const DropoutOptions& d = f.dropouts;
  if (d.Any()) {
    out << "  dropouts:\n";
    WriteGaps(out, "camera_gaps", d.camera_gaps);
    WriteGaps(out, "imu_gaps", d.imu_gaps);
    WriteGaps(out, "orientation_gaps", d.orientation_gaps);
    out << "    camera_drop_fraction: " << Num(d.camera_drop_fraction) << "\n";
  }
}

void WriteFaults(std::ostream& out, const FaultOptions& f) {
  if (!f.Any()) return;
  out << "faults:\n"
      << "  camera_focal_scale: " << Num(f.camera_focal_scale) << "\n"
      << "  orientation_mount_error_deg: " << Vec(f.orientation_mount_error_S_rad / kRadiansPerDegree) << "\n"
      << "  camera_stamp_offset_s: " << Num(f.camera_stamp_offset_s) << "\n"
      << "  camera_stamp_drift_s_per_s: " << Num(f.camera_stamp_drift_s_per_s) << "\n";
  WriteSceneFaults(out, f);
}

}  // namespace

std::string ScenarioYaml(const Scenario& s, const std::string& header) {
  std::ostringstream out;
  out << "%YAML:1.0\n";
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "# Units are in the key names; docs/simulator.md lists every key.\n\n"
      << "seed: " << s.seed << "\n"
      << "duration_s: " << Num(s.duration_s) << "\n"
      << "gravity_mps2: " << Num(s.gravity_mps2) << "\n";
  WriteCamera(out, s.camera);
  WriteRender(out, s.render);
  WriteScene(out, s.scene);
  WriteInertialUnit(out, s.inertial_unit, s.ground_truth);
  WriteMotion(out, s.motion);
  WriteMarkers(out, s.markers);
  WriteFaults(out, s.faults);
  return out.str();
}

void WriteScenarioFile(const Scenario& scenario, const std::string& header, const std::string& path) {
  std::ofstream file(path);
  file << ScenarioYaml(scenario, header);
  file.close();
  if (!file) throw core::Error(path + ": cannot write the scenario file");
}

}  // namespace mimic::tools::simulate
