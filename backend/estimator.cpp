#include "backend/estimator.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "backend/accel_measurement.h"
#include "backend/bootstrap_check.h"
#include "backend/ekf_predict.h"
#include "backend/ekf_update.h"
#include "backend/feature_initialization.h"
#include "backend/gyro_measurement.h"
#include "backend/image_measurement.h"
#include "backend/inverse_depth.h"
#include "backend/known_feature_bootstrap.h"
#include "backend/one_point_ransac.h"
#include "backend/orientation_measurement.h"
#include "backend/orientation_noise.h"
#include "core/rotation.h"
#include "frontend/active_search.h"
#include "frontend/feature_selection.h"

namespace mimic::backend {
namespace {
constexpr int kQuaternionNormRows = 1;
}  // namespace

namespace {

constexpr double kSecondsPerNanosecond = 1e-9;

using Clock = std::chrono::steady_clock;
double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

frontend::PredictedMeasurement ToPredicted(const ImagePrediction& p) {
  frontend::PredictedMeasurement m;
  m.h_px = p.uv_px;
  m.S_px2 = p.S_px2;
  return m;
}

}  // namespace

// One feature of the map: a point (known or promoted) or a ray in depth initialization.
struct Estimator::MapEntry {
  int id = 0;
  bool known = false;
  std::string tag;
  std::shared_ptr<PointFeature> point;  // set for a point feature
  std::shared_ptr<RayFeature> ray;      // set while in depth initialization
  std::shared_ptr<InverseDepthFeature> idp;  // set while an inverse-depth feature
  std::optional<frontend::DepthParticles> particles;
  frontend::FeatureMatchStats stats;
  int first_frame = 0;
  Eigen::Vector2d first_uv_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  int promoted_frame = 0;
  Eigen::Vector3d p_W_at_promotion_m = Eigen::Vector3d::Zero();

  // Measured in the EKF (a point, or an inverse-depth feature), not a ray.
  bool measured() const { return point || idp; }
  // The variable the image measures: the point or the inverse-depth feature.
  const Variable& variable() const {
    return point ? static_cast<const Variable&>(*point) : static_cast<const Variable&>(*idp);
  }
};

// What one frame's steps hand each other.
struct Estimator::FrameWork {
  std::vector<MapEntry*> points;
  std::vector<std::optional<ImagePrediction>> point_predictions;  // aligned with points
  std::vector<frontend::SelectionCandidate> candidates;           // aligned with points
  frontend::FeatureSelection selection;

  std::vector<MapEntry*> rays;
  // Per ray, one prediction per depth particle (aligned with DepthParticles::depths_m()).
  std::vector<std::vector<std::optional<frontend::PredictedMeasurement>>> particle_predictions;
  std::vector<std::optional<Eigen::Vector2d>> ray_matches;  // aligned with rays

  std::vector<Eigen::Vector2d> predicted_uv_px;  // every feature in front, for detection
  // The image search's matches of points: indices into `points`, and the measured pixels.
  std::vector<int> matched;
  std::vector<Eigen::Vector2d> matched_z_px;
  FrameResult* result = nullptr;
  // result->features: points first (same order), then rays.
  FeatureReport& point_report(size_t i) { return result->features[i]; }
  FeatureReport& ray_report(size_t j) { return result->features[points.size() + j]; }
};

Estimator::Estimator(const FilterOptions& filter, const frontend::FrontendOptions& frontend,
                     const core::CameraModel& camera, const Eigen::Quaterniond& q_IS)
    : filter_(filter),
      frontend_(frontend),
      camera_(camera),
      q_IS_(q_IS.normalized()),
      probation_(filter.bootstrap),
      detector_(frontend.detection) {
  // With the accelerometer measuring a, the model's jerk noise need not smooth it.
  if (filter_.sensors.use_accelerometer) {
    filter_.process.sigma_jerk_mps3 = filter_.process.sigma_jerk_with_accelerometer_mps3;
  }
  // Long enough for any offset the prior allows (4σ beyond its mean).
  const TimeOffsetOptions& td = filter_.time_offset;
  if (td.estimate && td.rotation_from_gyro) {
    gyro_window_.emplace(std::abs(td.initial_s) + 4.0 * td.sigma_s + td.gyro_min_window_s);
  }
}

Estimator::~Estimator() = default;

std::optional<FrameResult> Estimator::AddSample(const core::SensorSample& sample) {
  if (const auto* frame = std::get_if<core::CameraFrame>(&sample)) return ProcessFrame(*frame);
  if (const auto* q = std::get_if<core::OrientationSample>(&sample)) AddOrientation(*q);
  if (const auto* imu = std::get_if<core::InertialSample>(&sample)) AddInertial(*imu);
  return std::nullopt;
}

bool Estimator::PredictTo(core::Timestamp_ns t_ns) {
  if (t_ns < t_state_ns_) {
    LOG(WARNING) << "sample at " << t_ns << " ns is older than the state (" << t_state_ns_
                 << " ns); dropped";
    return false;
  }
  const double dt_s = static_cast<double>(t_ns - t_state_ns_) * kSecondsPerNanosecond;
  const EkfStatus status = Predict(filter_.process, dt_s, state_.get());
  if (status != EkfStatus::kOk) {
    LOG(WARNING) << "prediction to " << t_ns << " ns failed: " << EkfStatusName(status);
    return false;
  }
  if (time_offset_ && dt_s > 0.0) {
    const double q = filter_.time_offset.random_walk_s_per_sqrt_s;
    state_->AddCovariance(*time_offset_, Eigen::Matrix<double, 1, 1>(q * q * dt_s));
  }
  t_state_ns_ = t_ns;
  return true;
}

bool Estimator::ApplyUpdate(const MeasurementStack& stack, const char* what, NisSum* tally,
                            int unconstrained_rows, const std::vector<const Variable*>& consider) {
  if (stack.empty()) return true;
  const UpdateResult result = Update(stack, state_.get(), consider);
  if (result.status == EkfStatus::kOk) {
    tally->Add(result.nis, static_cast<int>(result.innovation.size()) - unconstrained_rows);
    return true;
  }
  ++rejected_updates_;
  LOG(WARNING) << what << " update at " << t_state_ns_ << " ns rejected: " << EkfStatusName(result.status);
  return false;
}

void Estimator::Align(const core::OrientationSample& sample) {
  // R^WO from this reading and the filter's current (vision-driven) orientation.
  const Eigen::Quaterniond q_WO_k =
      AlignSensorReference(core::QuatFromWxyz(state_->Value(state_->q_WI())), q_IS_, sample.q_OS);
  if (!aligned_) {
    aligned_ = true;
    alignment_end_ns_ = sample.t_ns + static_cast<core::Timestamp_ns>(
                                          filter_.alignment_window_s / kSecondsPerNanosecond);
    alignment_mean_ = core::RotationMean();
  }
  alignment_mean_.Add(q_WO_k);
  q_WO_ = alignment_mean_.Mean();
}

void Estimator::StartAlignmentEstimate() {
  if (alignment_ || !(filter_.initial_sigma_alignment_rad > 0.0)) return;
  const double sigma_rad = filter_.initial_sigma_alignment_rad;
  alignment_ = state_->AddSensorAlignment(Eigen::Vector3d::Zero(),
                                          sigma_rad * sigma_rad * Eigen::Matrix3d::Identity());
}

void Estimator::AddOrientation(const core::OrientationSample& sample) {
  latest_orientation_ = sample;
  q_OS_now_.AddReading(sample);
  if (!state_) return;
  // No reading at bootstrap: R^WO is fixed from the pose the filter has at the first one.
  // Within the alignment window the readings refine R^WO instead of measuring q^WI.
  if (!aligned_ || sample.t_ns <= alignment_end_ns_) {
    if (PredictTo(sample.t_ns)) Align(sample);
    return;
  }
  StartAlignmentEstimate();
  if (!filter_.sensors.use_orientation) return;  // no update, so no prediction to this time
  if (!PredictTo(sample.t_ns)) return;
  MeasurementStack stack;
  const Eigen::Quaterniond z = OrientationFromSensor(q_WO_, sample.q_OS, q_IS_);
  AppendOrientationMeasurement(*state_, z, OrientationMeasurementCovariance(filter_.measurement, z),
                               &stack, alignment_.get());
  // The measured quaternion's 4 components carry 3 degrees of freedom: along q itself (its
  // norm) the innovation is ~0, so its NIS is χ²(3).
  ApplyUpdate(stack, "orientation", &innovations_.orientation, kQuaternionNormRows);
}

void Estimator::AddInertial(const core::InertialSample& sample) {
  // The world-frame acceleration needs R^WO R^OS: nothing to do before both are known.
  if (!latest_orientation_) return;
  q_OS_now_.AddRate(sample.t_ns, sample.w_S_radps);
  if (gyro_window_) gyro_window_->Add(sample.t_ns, InterfaceRateFromGyro(q_IS_, sample.w_S_radps));
  const bool use_accel = filter_.sensors.use_accelerometer;
  const bool use_gyro = filter_.sensors.use_gyroscope;
  if (!state_ || !aligned_ || !(use_accel || use_gyro)) return;
  if (!PredictTo(sample.t_ns)) return;
  MeasurementStack stack;
  if (use_accel) {
    const Eigen::Vector3d a_W_measured_mps2 =
        WorldAccelFromSpecificForce(q_WO_, q_OS_now_.q_OS(), sample.f_S_mps2, filter_.gravity_mps2);
    AppendAccelerationMeasurement(*state_, a_W_measured_mps2, filter_.measurement.sigma_accel_mps2,
                                  &stack, alignment_.get(), filter_.gravity_mps2);
  }
  if (use_gyro) {
    AppendGyroMeasurement(*state_, InterfaceRateFromGyro(q_IS_, sample.w_S_radps),
                          filter_.measurement.sigma_gyro_radps, &stack);
  }
  ApplyUpdate(stack, "inertial", &innovations_.inertial);
}

void Estimator::LoadKnownPatches() {
  if (known_patches_) return;
  const int patch_size_px = frontend_.detection.patch_size_px;
  known_patches_.emplace();
  for (const KnownFeature& known : filter_.known_features) {
    cv::Mat patch;
    if (!known.patch_file.empty()) {
      patch = cv::imread(known.patch_file, cv::IMREAD_GRAYSCALE);
      if (patch.empty() || patch.rows != patch_size_px || patch.cols != patch_size_px) {
        LOG(WARNING) << "known feature " << known.name << ": cannot use patch " << known.patch_file
                     << " (needs a " << patch_size_px << "x" << patch_size_px << " grey image)";
        patch = cv::Mat();
      }
    }
    known_patches_->push_back(patch);
  }
}

bool Estimator::Bootstrap(const core::CameraFrame& frame) {
  LoadKnownPatches();
  InterfaceState x0;
  x0.p_WI_m = filter_.initial_p_WI_m;
  x0.q_WI = filter_.initial_q_WI.normalized();
  InterfaceSigmas sigmas;
  sigmas.position_m = filter_.initial_sigma_position_m;
  sigmas.orientation_rad = filter_.initial_sigma_orientation_rad;
  sigmas.velocity_mps = filter_.initial_sigma_velocity_mps;
  sigmas.angular_velocity_radps = filter_.initial_sigma_angular_velocity_radps;
  sigmas.accel_mps2 = filter_.initial_sigma_accel_mps2;
  sigmas.bias_mps2 = filter_.initial_sigma_bias_mps2;
  InterfaceMatrix P0 = InterfaceCovariance(x0.q_WI, sigmas);

  // The start pose measured from the known features' patches (PnP), where they have any;
  // otherwise (the simulated datasets) the assumed pose above.
  std::vector<KnownFeatureTemplate> templates;
  for (size_t i = 0; i < filter_.known_features.size(); ++i) {
    if ((*known_patches_)[i].empty()) continue;
    const KnownFeature& known = filter_.known_features[i];
    templates.push_back({known.name, known.p_W_m, (*known_patches_)[i]});
  }
  const KnownFeatureBootstrapOptions& bootstrap = filter_.bootstrap;
  // Without vision nothing can see the known features: the start is taken as assumed.
  const bool verify = bootstrap.verify && filter_.sensors.use_vision;
  if (filter_.sensors.use_vision && bootstrap.use_pnp && !templates.empty()) {
    ++bootstrap_attempts_;
    const KnownFeatureBootstrap pnp = BootstrapFromKnownFeatures(
        frame.image, camera_, templates, x0.p_WI_m, x0.q_WI, bootstrap, frontend_.matching);
    for (size_t i = 0; i < templates.size(); ++i) {
      const frontend::MatchResult& m = pnp.searches[i].match;
      VLOG(1) << "bootstrap: " << templates[i].name << " " << frontend::ToString(m.outcome)
              << " at (" << m.uv_px.transpose() << ") px, NSSD " << m.normalized_ssd;
    }
    if (pnp.pose.ok) {
      x0.p_WI_m = pnp.pose.p_WI_m;
      x0.q_WI = pnp.pose.q_WI;
      start_pose_from_pnp_ = true;
      P0 = InterfaceCovariance(x0.q_WI, sigmas);
      // (p, δθ) → (p, q) with q = q(δθ) ⊗ q̂: ∂q/∂δθ = QuatRightMatrix(q̂) [0ᵀ; I/2], as in
      // InterfaceCovariance. p and q are adjacent in the layout.
      static_assert(InterfaceLayout::kOrientation == InterfaceLayout::kPosition + 3);
      Eigen::Matrix<double, 7, 6> T = Eigen::Matrix<double, 7, 6>::Zero();
      T.topLeftCorner<3, 3>().setIdentity();
      T.bottomRightCorner<4, 3>() =
          core::QuatRightMatrix(x0.q_WI) * core::dQuatFromRotationVector_dTheta(Eigen::Vector3d::Zero());
      P0.block<7, 7>(InterfaceLayout::kPosition, InterfaceLayout::kPosition) =
          T * pnp.pose.P_pose * T.transpose();
      LOG(INFO) << "bootstrap: PnP on " << pnp.num_matched << " of " << templates.size()
                << " known features (frame " << frame_index_ << "): p_WI (" << x0.p_WI_m.transpose()
                << ") m, q_WI (" << core::QuatToWxyz(x0.q_WI).transpose() << "), max reprojection "
                << pnp.pose.max_reprojection_error_px << " px, sigma_p "
                << std::sqrt(pnp.pose.P_pose.topLeftCorner<3, 3>().trace()) << " m, sigma_theta "
                << std::sqrt(pnp.pose.P_pose.bottomRightCorner<3, 3>().trace()) << " rad";
    } else if (verify) {
      WaitFor("the PnP on the known features' patches failed (" + pnp.pose.failure + ")");
      return false;
    } else if (bootstrap.wait_for_pnp && bootstrap_attempts_ < bootstrap.max_wait_frames) {
      LOG(WARNING) << "bootstrap: PnP failed on frame " << frame_index_ << " ("
                   << pnp.pose.failure << "); trying the next frame";
      return false;
    } else {
      LOG(WARNING) << "bootstrap: PnP failed on frame " << frame_index_ << " ("
                   << pnp.pose.failure << "); starting from the assumed pose filter.initial_*";
    }
  }
  // Found before the state exists: with verification their corners decide whether it may.
  const std::vector<std::optional<KnownFeatureCut>> cuts = CutKnownFeatures(frame.image, x0);
  if (verify && !start_pose_from_pnp_ && !AssumedStartVerified(cuts, x0)) return false;

  state_ = std::make_unique<EkfState>(x0, P0);
  if (filter_.time_offset.estimate) {
    const double sigma_s = filter_.time_offset.sigma_s;
    time_offset_ = state_->AddTimeOffset(filter_.time_offset.initial_s, sigma_s * sigma_s);
  }
  t_state_ns_ = frame.t_ns;
  if (latest_orientation_) Align(*latest_orientation_);
  bootstrap_missing_.clear();
  stage_ = verify ? BootstrapStage::kProbation : BootstrapStage::kVerified;
  if (verify) probation_.Start(frame.t_ns);

  const int patch_size_px = frontend_.detection.patch_size_px;
  int with_patch = 0;
  for (size_t i = 0; i < filter_.known_features.size(); ++i) {
    const KnownFeature& known = filter_.known_features[i];
    cv::Mat patch = (*known_patches_)[i];
    if (!known.patch_file.empty()) {
      if (patch.empty()) continue;  // unusable file, warned about when loading
    } else if (filter_.sensors.use_vision) {
      if (!cuts[i]) {
        LOG(WARNING) << "known feature " << known.name
                     << " does not project into the first frame from the initial pose; left out";
        continue;
      }
      const KnownFeatureCut& cut = *cuts[i];
      if (cut.at_corner) {
        LOG(WARNING) << "known feature " << known.name << ": the image's corner is "
                     << cut.corner_offset_px << " px from its projection (the calibration or the "
                     << "start pose is off); patch cut at the corner (" << cut.uv_px.transpose() << ") px";
      } else {
        LOG(INFO) << "known feature " << known.name << ": patch cut at its projection (corner "
                  << (std::isnan(cut.corner_offset_px) ? std::string("not found")
                                                       : std::to_string(cut.corner_offset_px) + " px away")
                  << ")";
      }
      cv::getRectSubPix(frame.image, cv::Size(patch_size_px, patch_size_px),
                        cv::Point2f(static_cast<float>(cut.uv_px.x()), static_cast<float>(cut.uv_px.y())),
                        patch);
    } else {
      continue;
    }
    auto entry = std::make_unique<MapEntry>();
    entry->id = next_feature_id_++;
    entry->known = true;
    entry->tag = known.name;
    entry->point = state_->AddKnownPoint(known.p_W_m, filter_.map.known_feature_sigma_m);
    entry->first_frame = entry->promoted_frame = frame_index_;
    entry->p_W_at_promotion_m = known.p_W_m;
    patches_.Add(entry->id, patch);
    map_.push_back(std::move(entry));
    ++with_patch;
  }
  LOG(INFO) << "bootstrap at " << frame.t_ns << " ns: " << with_patch << " of "
            << filter_.known_features.size() << " known features in the first frame"
            << (aligned_ ? "" : "; R^WO waits for the first orientation sample");
  if (filter_.sensors.use_vision && with_patch == 0) {
    LOG(WARNING) << "no known feature in view at bootstrap: vision has no scale reference";
  }
  return true;
}

std::vector<std::optional<KnownFeatureCut>> Estimator::CutKnownFeatures(const cv::Mat& image,
                                                                       const InterfaceState& x0) const {
  const int patch_size_px = frontend_.detection.patch_size_px;
  const double margin_px = patch_size_px / 2 + 1;  // the whole patch and its gradient inside
  std::vector<std::optional<KnownFeatureCut>> cuts(filter_.known_features.size());
  if (!filter_.sensors.use_vision) return cuts;
  for (size_t i = 0; i < filter_.known_features.size(); ++i) {
    const KnownFeature& known = filter_.known_features[i];
    if (!known.patch_file.empty()) continue;
    const auto projection = ProjectWorldPoint(camera_, x0.p_WI_m, core::QuatToWxyz(x0.q_WI), known.p_W_m);
    if (!projection || !camera_.IsInImage(projection->uv_px, margin_px)) continue;
    // Sub-pixel cut, centred on the corner the feature is when the image puts it clearly
    // elsewhere than its projection, on the projection otherwise.
    cuts[i] = CutKnownFeature(image, projection->uv_px, filter_.bootstrap, patch_size_px,
                              frontend_.detection.min_eigenvalue_grey2);
  }
  return cuts;
}

bool Estimator::AssumedStartVerified(const std::vector<std::optional<KnownFeatureCut>>& cuts,
                                     const InterfaceState& x0) {
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> p_W_m;
  std::vector<Eigen::Vector2d> corners_px;  // NaN: not found, or not projecting into the frame
  for (size_t i = 0; i < filter_.known_features.size(); ++i) {
    const KnownFeature& known = filter_.known_features[i];
    if (!known.patch_file.empty()) continue;
    names.push_back(known.name);
    p_W_m.push_back(known.p_W_m);
    corners_px.push_back(cuts[i] ? cuts[i]->corner_uv_px
                                 : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  }
  const AssumedStartCheck check =
      CheckAssumedStart(camera_, names, p_W_m, corners_px, x0.p_WI_m, x0.q_WI, filter_.bootstrap);
  if (!check.verified) {
    WaitFor(check.missing);
    return false;
  }
  LOG(INFO) << "bootstrap: the assumed start verified on frame " << frame_index_ << ": "
            << check.found << " known features found as corners, their PnP pose "
            << check.position_disagreement_m << " m and " << check.orientation_disagreement_rad
            << " rad from it, max reprojection " << check.pnp->max_reprojection_error_px << " px";
  return true;
}

FrameResult Estimator::ProcessFrame(const core::CameraFrame& frame) {
  FrameResult result;
  result.t_ns = frame.t_ns;
  if (!state_ && !Bootstrap(frame)) {
    ++frame_index_;
    return WaitingResult(frame.t_ns);
  }
  result.bootstrapped = true;

  FrameWork work;
  work.result = &result;
  Clock::time_point start = Clock::now();
  PredictTo(frame.t_ns);
  result.times.predict_ms = MillisecondsSince(start);

  if (filter_.sensors.use_vision) {
    start = Clock::now();
    SelectFeatures(&work);
    result.times.select_ms = MillisecondsSince(start);
    start = Clock::now();
    Measure(frame.image, &work);
    result.times.measure_ms = MillisecondsSince(start);
    start = Clock::now();
    UpdateWithImage(&work);
    result.times.update_ms = MillisecondsSince(start);
    start = Clock::now();
    ManageMap(frame.image, &work);
    result.times.map_ms = MillisecondsSince(start);
  }

  FillPose(&result);
  result.innovations = innovations_;
  innovations_ = InnovationTally{};
  result.health = CheckHealth(*state_);
  if (!result.health.ok()) {
    LOG(ERROR) << "frame " << frame_index_ << ": filter unhealthy: " << result.health.message;
  }
  if (stage_ == BootstrapStage::kProbation && !JudgeProbation(result)) {
    ++frame_index_;
    FrameResult waiting = WaitingResult(frame.t_ns);
    waiting.bootstrap_withdrawn = true;
    return waiting;
  }
  result.bootstrap_stage = stage_;
  ++frame_index_;
  return result;
}

FrameResult Estimator::WaitingResult(core::Timestamp_ns t_ns) const {
  // No state: the assumed pose stands in, and the frame says what the start still lacks.
  FrameResult result;
  result.t_ns = t_ns;
  result.p_WI_m = filter_.initial_p_WI_m;
  result.q_WI = filter_.initial_q_WI.normalized();
  result.bootstrap_stage = BootstrapStage::kWaiting;
  result.bootstrap_missing = bootstrap_missing_;
  return result;
}

void Estimator::WaitFor(const std::string& missing) {
  // Logged when it changes, not on every frame of a long wait.
  if (missing != bootstrap_missing_) {
    LOG(INFO) << "bootstrap: waiting for the known features on frame " << frame_index_ << ": "
              << missing;
  }
  bootstrap_missing_ = missing;
}

bool Estimator::JudgeProbation(const FrameResult& result) {
  int known_matched = 0;
  for (const FeatureReport& f : result.features) {
    known_matched += f.known && f.status == FeatureTrackStatus::kMeasured ? 1 : 0;
  }
  switch (probation_.Judge(result.t_ns, known_matched)) {
    case BootstrapProbation::Verdict::kHolding: return true;
    case BootstrapProbation::Verdict::kPassed:
      stage_ = BootstrapStage::kVerified;
      LOG(INFO) << "bootstrap verified on frame " << frame_index_ << ": the known features kept "
                << "matching for " << filter_.bootstrap.probation_s << " s";
      return true;
    case BootstrapProbation::Verdict::kWithdrawn: break;
  }
  ++withdrawals_;
  LOG(WARNING) << "frame " << frame_index_ << ": bootstrap withdrawn, " << probation_.withdrawal_reason()
               << "; waiting for the known features again";
  // Everything the start gave is forgotten: the state, the map, R^WO.
  state_.reset();
  map_.clear();
  patches_ = frontend::PatchStore();
  aligned_ = false;
  alignment_end_ns_ = 0;
  alignment_mean_ = core::RotationMean();
  alignment_.reset();
  time_offset_.reset();
  q_WO_ = Eigen::Quaterniond::Identity();
  start_pose_from_pnp_ = false;
  bootstrap_attempts_ = 0;
  innovations_ = InnovationTally{};
  t_state_ns_ = 0;
  stage_ = BootstrapStage::kWaiting;
  bootstrap_missing_ = "bootstrap withdrawn: " + probation_.withdrawal_reason();
  return false;
}

void Estimator::SelectFeatures(FrameWork* work) const {
  const double sigma_px = filter_.measurement.sigma_pixel_px;
  const ExposurePose exposure = Exposure();
  for (const auto& entry : map_) {
    if (entry->measured()) work->points.push_back(entry.get());
    if (entry->ray) work->rays.push_back(entry.get());
  }
  work->result->features.resize(work->points.size() + work->rays.size());

  for (size_t i = 0; i < work->points.size(); ++i) {
    MapEntry& entry = *work->points[i];
    auto prediction = PredictEntry(entry, exposure);
    frontend::SelectionCandidate candidate;
    candidate.in_view = prediction.has_value() && prediction->depth_m > 0.0;
    candidate.first = entry.known && stage_ == BootstrapStage::kProbation;
    FeatureReport& report = work->point_report(i);
    report.id = entry.id;
    report.known = entry.known;
    report.status = FeatureTrackStatus::kNotTried;
    if (candidate.in_view) {
      candidate.prediction = ToPredicted(*prediction);
      report.predicted_uv_px = prediction->uv_px;
      report.S_px2 = prediction->S_px2;
    }
    work->candidates.push_back(candidate);
    work->point_predictions.push_back(std::move(prediction));
  }
  work->selection = frontend::SelectFeaturesToMeasure(
      work->candidates, cv::Size(camera_.width_px(), camera_.height_px()),
      frontend_.detection.patch_size_px, frontend_.selection, frontend_.matching);
  // New corners keep away from every point in front, except, when unsearchable features are
  // retired, from those too uncertain to search: their predicted pixel claims no area.
  std::vector<bool> unsearchable(work->points.size(), false);
  if (filter_.map.retire_unsearchable_after_frames > 0) {
    for (const int i : work->selection.not_searchable) unsearchable[i] = true;
  }
  for (size_t i = 0; i < work->points.size(); ++i) {
    if (work->candidates[i].in_view && !unsearchable[i]) {
      work->predicted_uv_px.push_back(work->point_predictions[i]->uv_px);
    }
  }

  for (size_t j = 0; j < work->rays.size(); ++j) {
    MapEntry& entry = *work->rays[j];
    const std::vector<double>& depths_m = entry.particles->depths_m();
    const std::vector<double> weights = entry.particles->weights();
    std::vector<std::optional<frontend::PredictedMeasurement>> predictions(depths_m.size());
    FeatureReport& report = work->ray_report(j);
    report.id = entry.id;
    report.status = FeatureTrackStatus::kInitializing;
    double best_weight = -1.0;
    for (size_t k = 0; k < depths_m.size(); ++k) {
      const auto p =
          PredictRayFeature(*state_, camera_, *entry.ray, depths_m[k], sigma_px, &exposure);
      if (!p || p->depth_m <= 0.0) continue;
      predictions[k] = ToPredicted(*p);
      if (weights[k] > best_weight) {
        best_weight = weights[k];
        report.predicted_uv_px = p->uv_px;
        report.S_px2 = p->S_px2;
      }
    }
    if (report.predicted_uv_px.allFinite()) work->predicted_uv_px.push_back(report.predicted_uv_px);
    work->particle_predictions.push_back(std::move(predictions));
  }
}

void Estimator::Measure(const cv::Mat& image, FrameWork* work) {
  // The predicted view every warp of this frame is made for.
  const frontend::CameraPose T_WI = CameraPoseEstimate();
  for (const int i : work->selection.not_searchable) ++work->points[i]->stats.consecutive_unsearchable;
  for (const int i : work->selection.to_measure) {
    MapEntry& entry = *work->points[i];
    entry.stats.consecutive_unsearchable = 0;
    const frontend::PredictedMeasurement& prediction = work->candidates[i].prediction;
    const std::optional<frontend::PatchTemplate> warped = WarpedPatch(entry, T_WI, prediction.h_px);
    const frontend::MatchResult match = frontend::SearchEllipse(
        image, warped ? *warped : patches_.Get(entry.id), prediction, frontend_.matching);
    FeatureReport& report = work->point_report(i);
    if (match.matched()) {
      // Counted, and measured or rejected, by the outlier tests (UpdateWithImage).
      report.matched_uv_px = match.uv_px;
      ScoreWarpNormals(entry, T_WI, image, match.uv_px);
      work->matched.push_back(i);
      work->matched_z_px.push_back(match.uv_px);
      continue;
    }
    entry.stats.Record(match.status());
    if (match.status() == frontend::MatchStatus::kFailed) report.status = FeatureTrackStatus::kFailed;
  }
  // Rays are searched over the union of their particles' ellipses; their match feeds the
  // depth distribution (ManageMap), not the EKF (Davison's partially initialized features).
  for (size_t j = 0; j < work->rays.size(); ++j) {
    const frontend::MatchResult match = frontend::SearchEllipses(
        image, patches_.Get(work->rays[j]->id), work->particle_predictions[j], frontend_.matching);
    work->ray_matches.push_back(match.matched() ? std::optional<Eigen::Vector2d>(match.uv_px)
                                                : std::nullopt);
    if (match.matched()) work->ray_report(j).matched_uv_px = match.uv_px;
  }
}

void Estimator::UpdateWithImage(FrameWork* work) {
  // The outlier tests of backend/one_point_ransac.h, in its steps.
  const OutlierOptions& outliers = filter_.outliers;
  std::vector<ImageMatch> matches;
  for (size_t k = 0; k < work->matched.size(); ++k) {
    matches.push_back({&*work->point_predictions[work->matched[k]], work->matched_z_px[k]});
  }
  // 1. The individual gate.
  std::vector<int> gated;  // indices into matches
  for (int k = 0; k < static_cast<int>(matches.size()); ++k) {
    if (MatchMahalanobisSquared(matches[k]) <= outliers.chi2_gate) gated.push_back(k);
  }
  // 2. The joint test: the low-innovation inliers among the gated matches.
  std::vector<int> accepted = gated;
  if (outliers.one_point_ransac && static_cast<int>(gated.size()) >= outliers.ransac_min_matches) {
    std::vector<ImageMatch> voters;
    for (const int k : gated) voters.push_back(matches[k]);
    accepted.clear();
    for (const int v : OnePointRansacSupport(*state_, voters, outliers.ransac_inlier_threshold_px)) {
      accepted.push_back(gated[v]);
    }
  }
  // 3. The update with them.
  std::vector<bool> measured(matches.size(), false);
  ApplyImageUpdate(matches, accepted, &measured);
  // 4. The rescue: the other gated matches predicted again from the updated state.
  if (accepted.size() < gated.size()) {
    const ExposurePose exposure = Exposure();  // of the updated state
    std::vector<ImagePrediction> again;
    std::vector<int> rescued;
    again.reserve(gated.size());
    for (const int k : gated) {
      if (measured[k]) continue;
      auto prediction = PredictEntry(*work->points[work->matched[k]], exposure);
      if (!prediction) continue;
      again.push_back(*prediction);
      if (MatchMahalanobisSquared({&again.back(), matches[k].z_px}) > outliers.chi2_gate) continue;
      matches[k].prediction = &again.back();
      rescued.push_back(k);
    }
    ApplyImageUpdate(matches, rescued, &measured);
  }
  // 5. Statuses and the match statistics: a rejected match counts against its feature.
  for (size_t k = 0; k < matches.size(); ++k) {
    const int i = work->matched[k];
    MapEntry& entry = *work->points[i];
    FeatureReport& report = work->point_report(i);
    report.status = measured[k] ? FeatureTrackStatus::kMeasured : FeatureTrackStatus::kRejected;
    entry.stats.Record(measured[k] ? frontend::MatchStatus::kMatched : frontend::MatchStatus::kFailed);
    if (measured[k]) ++work->result->features_measured;
  }
}

void Estimator::ApplyImageUpdate(const std::vector<ImageMatch>& matches,
                                 const std::vector<int>& which, std::vector<bool>* measured) {
  MeasurementStack stack;
  for (const int k : which) AppendImageMeasurement(*matches[k].prediction, matches[k].z_px, &stack);
  if (stack.empty() ||
      !ApplyUpdate(stack, "image", &innovations_.image, 0, ImageConsiderVariables())) {
    return;
  }
  for (const int k : which) (*measured)[k] = true;
}

void Estimator::ManageMap(const cv::Mat& image, FrameWork* work) {
  DeleteFailingFeatures();
  UpdateInitializingFeatures(work);
  ConvertLinearFeatures();
  DetectNewFeature(image, *work);
  work->result->features_in_map = 0;
  work->result->features_initializing = 0;
  // An inverse-depth feature is measured like a point but is not yet one (MapPoints).
  for (const auto& entry : map_) {
    if (entry->measured()) ++work->result->features_in_map;
    if (entry->ray || entry->idp) ++work->result->features_initializing;
  }
}

void Estimator::DeleteFailingFeatures() {
  auto failing = [this](const std::unique_ptr<MapEntry>& entry) {
    if (!entry->measured() || entry->known) return false;  // the known features define W
    const int retire_after = filter_.map.retire_unsearchable_after_frames;
    const bool unsearchable = retire_after > 0 && entry->stats.consecutive_unsearchable >= retire_after;
    if (!unsearchable && !frontend::ShouldDeleteFeature(entry->stats, filter_.map.min_attempts_before_deletion,
                                                        filter_.map.min_success_ratio)) {
      return false;
    }
    VLOG(1) << "frame " << frame_index_ << ": feature " << entry->id
            << (unsearchable ? " retired (unsearchable for " + std::to_string(retire_after) + " frames)"
                             : " deleted (" + std::to_string(entry->stats.successes) + " of " +
                                   std::to_string(entry->stats.attempts) + " matched)");
    state_->Remove(entry->variable());
    patches_.Remove(entry->id);
    return true;
  };
  map_.erase(std::remove_if(map_.begin(), map_.end(), failing), map_.end());
}

void Estimator::UpdateInitializingFeatures(FrameWork* work) {
  for (size_t j = 0; j < work->rays.size(); ++j) {
    MapEntry& entry = *work->rays[j];
    if (work->ray_matches[j]) {
      entry.particles->Update(work->particle_predictions[j], *work->ray_matches[j]);
    } else {
      entry.particles->UpdateWithoutMeasurement();
    }
    if (entry.particles->status() == frontend::DepthInitStatus::kPromoted) {
      const frontend::DepthEstimate depth = entry.particles->Estimate();
      entry.point = state_->ReplaceRayByPoint(*entry.ray, depth.mean_m, std::sqrt(depth.variance_m2));
      entry.ray.reset();
      entry.particles.reset();
      entry.promoted_frame = frame_index_;
      VLOG(1) << "frame " << frame_index_ << ": feature " << entry.id << " promoted at "
              << depth.mean_m << " m after " << frame_index_ - entry.first_frame << " frames";
      entry.p_W_at_promotion_m = state_->Value(*entry.point);
    }
  }
  auto abandoned = [this](const std::unique_ptr<MapEntry>& entry) {
    if (!entry->ray || entry->particles->status() != frontend::DepthInitStatus::kAbandoned) {
      return false;
    }
    VLOG(1) << "frame " << frame_index_ << ": feature " << entry->id << " abandoned after "
            << frame_index_ - entry->first_frame << " frames";
    state_->Remove(*entry->ray);
    patches_.Remove(entry->id);
    return true;
  };
  map_.erase(std::remove_if(map_.begin(), map_.end(), abandoned), map_.end());
}

void Estimator::DetectNewFeature(const cv::Mat& image, const FrameWork& work) {
  // Rays wait for their particles; an inverse-depth feature is measured at once, so it does
  // not count against max_initializing_features.
  int num_initializing = 0;
  for (const auto& entry : map_) num_initializing += entry->ray ? 1 : 0;
  const int max_features = filter_.map.max_point_features;
  if (max_features > 0 && static_cast<int>(map_.size()) >= max_features) return;
  if (!frontend::ShouldDetectNewFeatures(work.selection.num_visible, num_initializing,
                                         frontend_.selection, frontend_.detection)) {
    return;
  }
  const frontend::DetectionResult detection = detector_.Detect(image, work.predicted_uv_px);
  if (!detection.detected()) return;
  auto entry = std::make_unique<MapEntry>();
  const double sigma_px = filter_.measurement.sigma_pixel_px;
  const ExposurePose exposure = Exposure();
  if (filter_.map.feature_initialization == FeatureInitialization::kInverseDepth) {
    entry->idp = AddInverseDepthFromPixel(camera_, detection.corner.uv_px, sigma_px,
                                          filter_.map.initial_inverse_depth_per_m,
                                          filter_.map.sigma_inverse_depth_per_m, state_.get(),
                                          &exposure);
    if (!entry->idp) return;
  } else {
    entry->ray = AddRayFromPixel(camera_, detection.corner.uv_px, sigma_px, state_.get(), &exposure);
    if (!entry->ray) return;
    entry->particles.emplace(frontend_.depth_init);
  }
  entry->id = next_feature_id_++;
  entry->first_frame = frame_index_;
  entry->first_uv_px = detection.corner.uv_px;
  std::optional<frontend::PatchWarpRecord> warp;
  if (frontend_.matching.warp_patches) {
    const frontend::CameraPose T_WI0 = CameraPoseEstimate();
    const Eigen::Vector3d n0_W = -(T_WI0.R_WI * camera_.Unproject(detection.corner.uv_px));
    warp.emplace(frontend::PatchWarpRecord{
        frontend::MakePatchReference(image, detection.corner.uv_px,
                                     frontend_.matching.warp_region_size_px, T_WI0),
        frontend::PatchNormal(n0_W, frontend_.matching)});
  }
  patches_.Add(entry->id, detection.corner.patch, std::move(warp));
  map_.push_back(std::move(entry));
}

std::optional<ImagePrediction> Estimator::PredictEntry(const MapEntry& entry,
                                                      const ExposurePose& exposure) const {
  const double sigma_px = filter_.measurement.sigma_pixel_px;
  if (entry.point) return PredictPointFeature(*state_, camera_, *entry.point, sigma_px, &exposure);
  if (entry.idp) return PredictInverseDepthFeature(*state_, camera_, *entry.idp, sigma_px, &exposure);
  return std::nullopt;
}

// t_d is seen only through the motion: ∂h/∂t_d = H_p v + H_q ∂q'/∂t_d. Where the camera is not
// seen to move, v̂ and ω̂ are their noise (and the gyro's unmodelled bias), and the linearized
// update would take that for motion: every image "confirms" that t̂_d · ω̂ shifted nothing,
// which pulls t̂_d toward 0 and shrinks its variance without any information on it (a bilinear
// model linearized where both factors are uncertain). So a frame's image update changes t_d
// only when its (v, ω) differ from rest by more than chance; otherwise t_d is a consider
// parameter of it (its uncertainty in S, its estimate and variance kept). With
// rotation_from_gyro, ω is the gyro's mean over the last gyro_min_window_s (noise σ_ω/√n): the
// state's ω̂ is one gyro sample's noise off, so motion passed for rest until about 0.15 rad/s,
// and meanwhile the orientation absorbed the offset's lag, t_d then short of it by a third
// (docs/filter.md, "Time offset, measured").
std::vector<const Variable*> Estimator::ImageConsiderVariables() const {
  if (!time_offset_) return {};
  Eigen::Matrix<double, 6, 1> u;
  u << state_->Value(state_->v_W()), state_->Value(state_->w_W());
  const Eigen::MatrixXd P_u = state_->JointCovariance({&state_->v_W(), &state_->w_W()});
  double chi2 = u.dot(P_u.ldlt().solve(u));
  if (gyro_window_) {
    // ω from the gyro's mean over the last window: its noise is σ_ω/√n, not the state's.
    int n = 0;
    const core::Timestamp_ns span_ns = core::SecondsToNanoseconds(filter_.time_offset.gyro_min_window_s);
    const std::optional<Eigen::Vector3d> w_I = gyro_window_->MeanRate(t_state_ns_ - span_ns, t_state_ns_, &n);
    if (w_I) {
      const Eigen::Vector3d v = state_->Value(state_->v_W());
      const double sigma_w = filter_.measurement.sigma_gyro_radps;
      chi2 = v.dot(state_->Covariance(state_->v_W(), state_->v_W()).ldlt().solve(v)) +
             n * w_I->squaredNorm() / (sigma_w * sigma_w);
    }
  }
  if (chi2 > filter_.time_offset.min_motion_chi2) return {};
  return {time_offset_.get()};
}

ExposurePose Estimator::Exposure() const {
  if (!time_offset_ || !gyro_window_) return ExposurePoseOf(*state_, time_offset_.get());
  // The gyro's mean over [exposure, stamp] (or [stamp, exposure]), at least gyro_min_window_s
  // long, ending at the stamp when the exposure lies ahead of the samples received.
  const double t_d_s = state_->Value(*time_offset_)(0);
  const core::Timestamp_ns span_ns = core::SecondsToNanoseconds(
      std::max(std::abs(t_d_s), filter_.time_offset.gyro_min_window_s));
  const core::Timestamp_ns t0_ns = t_d_s < 0.0 ? t_state_ns_ - span_ns : t_state_ns_;
  const std::optional<Eigen::Vector3d> w_I = gyro_window_->MeanRate(t0_ns, t0_ns + span_ns);
  if (!w_I) return ExposurePoseOf(*state_, time_offset_.get());
  return ExposurePoseOf(*state_, time_offset_.get(), &*w_I);
}

std::optional<Eigen::Vector3d> Estimator::PointEstimate(const MapEntry& entry) const {
  if (entry.point) return state_->Value(*entry.point);
  if (!entry.idp) return std::nullopt;
  const InverseDepthFeature::Vector f = state_->Value(*entry.idp);
  if (!(InverseDepthFeature::InverseDepth(f) > 0.0)) return std::nullopt;
  return InverseDepthFeature::Point(f);
}

void Estimator::ConvertLinearFeatures() {
  const Eigen::Vector3d p_WI_m = state_->Value(state_->p_WI());
  for (const auto& entry : map_) {
    if (!entry->idp) continue;
    const double index = LinearityIndex(*state_, *entry->idp, p_WI_m);
    if (!(index < filter_.map.max_linearity_index)) continue;
    entry->point = state_->ReplaceInverseDepthByPoint(*entry->idp);
    entry->idp.reset();
    entry->promoted_frame = frame_index_;
    entry->p_W_at_promotion_m = state_->Value(*entry->point);
    VLOG(1) << "frame " << frame_index_ << ": feature " << entry->id << " converted to a point at "
            << (entry->p_W_at_promotion_m - p_WI_m).norm() << " m (linearity index " << index << ")";
  }
}

frontend::CameraPose Estimator::CameraPoseEstimate() const {
  const ExposurePose exposure = Exposure();
  frontend::CameraPose pose;
  pose.R_WI = core::QuatFromWxyz(exposure.q_WI_wxyz).normalized().toRotationMatrix();
  pose.p_WI_m = exposure.p_WI_m;
  return pose;
}

std::optional<frontend::PatchTemplate> Estimator::WarpedPatch(const MapEntry& entry,
                                                              const frontend::CameraPose& T_WI,
                                                              const Eigen::Vector2d& uv_px) const {
  // Only detected features get a warp record, and only with warp_patches on.
  const frontend::PatchWarpRecord* warp = patches_.Warp(entry.id);
  const std::optional<Eigen::Vector3d> y_W_m = PointEstimate(entry);
  if (!warp || !y_W_m) return std::nullopt;
  const int size_px = frontend_.detection.patch_size_px;
  const frontend::WarpProbe probe =
      frontend::MakeWarpProbe(camera_, T_WI, uv_px, frontend::WarpStepPx(size_px));
  const std::optional<cv::Mat> warped = frontend::WarpPatch(
      warp->reference, camera_, *y_W_m, warp->normal.best_W(), probe, size_px);
  if (!warped) {
    VLOG(2) << "frame " << frame_index_ << ": feature " << entry.id << " matched unwarped";
    return std::nullopt;
  }
  frontend::PatchTemplate warped_patch(*warped);
  // A warp that stretches the patch over a flat part of the region would not be searched at
  // all (flat-patch); the saved patch still can be.
  if (warped_patch.stddev_grey() < frontend_.matching.min_patch_stddev) return std::nullopt;
  return warped_patch;
}

void Estimator::ScoreWarpNormals(const MapEntry& entry, const frontend::CameraPose& T_WI,
                                 const cv::Mat& image, const Eigen::Vector2d& uv_px) {
  frontend::PatchWarpRecord* warp = patches_.MutableWarp(entry.id);
  const std::optional<Eigen::Vector3d> y_W_m = PointEstimate(entry);
  if (!warp || !y_W_m) return;
  const std::vector<double> scores =
      frontend::ScoreNormals(warp->normal, warp->reference, camera_, *y_W_m,
                             T_WI, image, uv_px, frontend_.detection.patch_size_px);
  if (!scores.empty()) warp->normal.AddScores(scores);
  VLOG(3) << "frame " << frame_index_ << ": feature " << entry.id << " normal hypothesis "
          << warp->normal.best_index() << ", n_W = " << warp->normal.best_W().transpose();
}

void Estimator::FillPose(FrameResult* result) const {
  const Eigen::Vector4d q_wxyz = state_->Value(state_->q_WI());
  result->p_WI_m = state_->Value(state_->p_WI());
  result->q_WI = core::QuatFromWxyz(q_wxyz).normalized();
  result->P_p_W_m2 = state_->Covariance(state_->p_WI());
  // dθ^W ≈ 2 vec(q_true ⊗ q_est⁻¹), linear in q_true: G = 2 · rows x, y, z of R(q_est⁻¹).
  const Eigen::Matrix<double, 3, 4> G =
      2.0 * core::QuatRightMatrix(result->q_WI.conjugate()).bottomRows<3>();
  const Eigen::Matrix4d P_q = state_->Covariance(state_->q_WI());
  result->P_theta_W_rad2 = G * P_q * G.transpose();
  result->P_theta_W_rad2 = 0.5 * (result->P_theta_W_rad2 + result->P_theta_W_rad2.transpose()).eval();
  result->P_p_theta_W = state_->Covariance(state_->p_WI(), state_->q_WI()) * G.transpose();
  result->v_W_mps = state_->Value(state_->v_W());
  result->b_W_mps2 = state_->Value(state_->b_W());
  if (result->features_in_map == 0 && result->features.empty()) {
    for (const auto& entry : map_) {
      if (entry->measured()) ++result->features_in_map;
    }
  }
  if (time_offset_) {
    result->time_offset = TimeOffsetEstimate{state_->Value(*time_offset_)(0),
                                             std::sqrt(state_->Covariance(*time_offset_)(0, 0))};
  }
}

std::optional<Eigen::Quaterniond> Estimator::settled_q_WO() const {
  if (!aligned_ || !latest_orientation_ || latest_orientation_->t_ns <= alignment_end_ns_) {
    return std::nullopt;
  }
  return q_WO_;
}

std::vector<MapPointReport> Estimator::MapPoints() const {
  std::vector<MapPointReport> out;
  if (!state_) return out;
  for (const auto& entry : map_) {
    if (!entry->point) continue;
    MapPointReport r;
    r.id = entry->id;
    r.p_W_m = state_->Value(*entry->point);
    r.P_p_W_m2 = state_->Covariance(*entry->point);
    r.known = entry->known;
    r.first_frame = entry->first_frame;
    r.first_uv_px = entry->first_uv_px;
    r.promoted_frame = entry->promoted_frame;
    r.p_W_at_promotion_m = entry->p_W_at_promotion_m;
    r.tag = entry->tag;
    out.push_back(r);
  }
  return out;
}

}  // namespace mimic::backend
