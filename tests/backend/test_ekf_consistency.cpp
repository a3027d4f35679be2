// Filter consistency on simulated data: a 3-D truth generated with the filter's own motion
// model and noise (Armesto's model, the rate-scaled Q), measured by the orientation sensor, the
// accelerometer and the camera (known features kept in view), filtered over many seeds. The
// average pose NEES must lie inside the two-sided 95 % chi-square bounds (Bar-Shalom's ANEES
// test), with all sensors and with vision only.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include <Eigen/Eigenvalues>

#include "backend/accel_measurement.h"
#include "backend/ekf_predict.h"
#include "backend/ekf_update.h"
#include "backend/image_measurement.h"
#include "backend/motion_model.h"
#include "backend/orientation_measurement.h"
#include "backend/state_health.h"
#include "core/camera.h"
#include "core/camera_calibration.h"
#include "core/chi_square.h"
#include "core/rotation.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

using test::DavisonCamera;

using L = InterfaceLayout;

// ---- Simulation ----------------------------------------------------------------------------

constexpr double kCameraPeriod_s = 1.0 / 30.0;
constexpr int kSteps = 90;   // 3 s at 30 Hz
constexpr int kSeeds = 20;
constexpr int kPoseDof = 6;  // position (3) + orientation as a rotation vector (3)
constexpr double kConfidence = 0.95;
constexpr double kImageMargin_px = 5.0;

// Known features are kept in view the way a map would be: those the (true) camera no longer
// sees are removed, and new ones are placed at random pixels and depths until kFeaturesInView
// are visible. Known features are fixed (zero covariance) and independent of the state, so
// placing them from the truth gives the filter no information beyond their measurements.
constexpr int kFeaturesInView = 12;  // MonoSLAM measures about 10 per frame
constexpr double kMinFeatureDepth_m = 1.0, kMaxFeatureDepth_m = 4.0;

struct SimulationOptions {
  bool use_inertial = true;
  ProcessNoiseOptions process;
  double sigma_orientation = 3e-3;
  double sigma_accel_mps2 = 0.5;
  double sigma_pixel_px = 1.0;
};

// Gentler than the paper's 6 m/s³ and 9 rad/s² (a wearer walking, not shaking the camera); the
// filter uses the same values (a consistency test needs the truth to follow the filter's model).
SimulationOptions DefaultSimulation() {
  SimulationOptions o;
  o.process.sigma_jerk_mps3 = 1.0;
  o.process.sigma_angular_accel_radps2 = 1.0;
  return o;
}

InterfaceSigmas InitialSigmas() {
  InterfaceSigmas s;
  s.position_m = 0.02;
  s.orientation_rad = 0.02;
  s.velocity_mps = 0.1;
  s.angular_velocity_radps = 0.1;
  s.accel_mps2 = 0.2;
  s.bias_mps2 = 0.05;
  return s;
}

Eigen::VectorXd SampleGaussian(const Eigen::MatrixXd& covariance, std::mt19937* rng) {
  // Covariances here can be singular (the quaternion's), so factor with an eigen-decomposition.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd z(covariance.rows());
  for (int i = 0; i < z.size(); ++i) z[i] = g(*rng) * std::sqrt(std::max(eig.eigenvalues()[i], 0.0));
  return eig.eigenvectors() * z;
}

// Pose error and its covariance: e = (p − p̂, δθ) with q = q(δθ) ⊗ q̂ (a world-frame error,
// like the motion model's), δθ ≈ 2 vec(q ⊗ q̂*), so ∂δθ/∂q = 2 · rows 1..3 of QuatRightMatrix(q̂*).
double PoseNees(const EkfState& state, const InterfaceVector& truth) {
  const Eigen::Vector3d p_hat = state.Value(state.p_WI());
  const Eigen::Quaterniond q_hat = core::QuatFromWxyz(state.Value(state.q_WI()));
  const Eigen::Quaterniond q_true = core::QuatFromWxyz(truth.segment<4>(L::kOrientation));
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = truth.segment<3>(L::kPosition) - p_hat;
  e.tail<3>() = core::RotationVectorFromQuat(q_true * q_hat.conjugate());
  Eigen::Matrix<double, 6, 7> J = Eigen::Matrix<double, 6, 7>::Zero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.bottomRightCorner<3, 4>() = 2.0 * core::QuatRightMatrix(q_hat.conjugate()).bottomRows<3>();
  const Eigen::MatrixXd P_pose = state.JointCovariance({&state.p_WI(), &state.q_WI()});
  const Eigen::Matrix<double, 6, 6> C = J * P_pose * J.transpose();
  return e.dot(C.ldlt().solve(e));
}

// One run: the per-step pose NEES after each update.
std::vector<double> RunOneSeed(const SimulationOptions& o, const core::CameraModel& camera,
                               unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const InterfaceState nominal;  // at the origin, at rest, I = W
  const InterfaceMatrix P0 = InterfaceCovariance(nominal.q_WI, InitialSigmas());
  // The truth starts at a sample of the filter's prior.
  InterfaceVector truth = nominal.ToVector() + SampleGaussian(P0, &rng);
  truth.segment<4>(L::kOrientation).normalize();

  EkfState state(nominal, P0);
  std::vector<std::shared_ptr<PointFeature>> features;
  std::uniform_real_distribution<double> u_px(kImageMargin_px, camera.width_px() - 1 - kImageMargin_px);
  std::uniform_real_distribution<double> v_px(kImageMargin_px, camera.height_px() - 1 - kImageMargin_px);
  std::uniform_real_distribution<double> depth_m(kMinFeatureDepth_m, kMaxFeatureDepth_m);

  std::vector<double> nees;
  for (int k = 0; k < kSteps; ++k) {
    // Truth: the same model with a noise sample of the same (rate-scaled) covariance.
    const ProcessNoiseVector n =
        SampleGaussian(ProcessNoiseCovariance(o.process, kCameraPeriod_s), &rng);
    truth = ArmestoPropagate(truth, n, kCameraPeriod_s);
    truth.segment<4>(L::kOrientation).normalize();
    EXPECT_EQ(Predict(o.process, kCameraPeriod_s, &state), EkfStatus::kOk);

    // Map upkeep: drop what the true camera cannot see, add known points to keep the view full.
    const Eigen::Vector3d p_true = truth.segment<3>(L::kPosition);
    const Eigen::Vector4d q_true = truth.segment<4>(L::kOrientation);
    const auto true_pixel = [&](const PointFeature& f) {
      const auto seen = ProjectWorldPoint(camera, p_true, q_true, state.Value(f));
      return seen && camera.IsInImage(seen->uv_px, kImageMargin_px) ? seen : std::nullopt;
    };
    for (auto it = features.begin(); it != features.end();) {
      if (true_pixel(**it)) {
        ++it;
      } else {
        state.Remove(**it);
        it = features.erase(it);
      }
    }
    while (static_cast<int>(features.size()) < kFeaturesInView) {
      const Eigen::Vector3d y_I = depth_m(rng) * camera.Unproject({u_px(rng), v_px(rng)});
      features.push_back(
          state.AddKnownPoint(p_true + core::RotationMatrixFromWxyz(q_true) * y_I, 0.0));
    }

    MeasurementStack stack;
    if (o.use_inertial) {
      Eigen::Vector4d q_m = q_true;
      for (int i = 0; i < 4; ++i) q_m[i] += o.sigma_orientation * gauss(rng);
      AppendOrientationMeasurement(state, core::QuatFromWxyz(q_m), o.sigma_orientation, &stack);
      Eigen::Vector3d a_m = truth.segment<3>(L::kAcceleration) + truth.segment<3>(L::kAccelBias);
      for (int i = 0; i < 3; ++i) a_m[i] += o.sigma_accel_mps2 * gauss(rng);
      AppendAccelerationMeasurement(state, a_m, o.sigma_accel_mps2, &stack);
    }
    for (const auto& f : features) {
      const auto seen = true_pixel(*f);
      const auto pred = PredictPointFeature(state, camera, *f, o.sigma_pixel_px);
      EXPECT_TRUE(seen && pred) << "seed " << seed << " step " << k;
      if (!seen || !pred) continue;
      const Eigen::Vector2d z =
          seen->uv_px + o.sigma_pixel_px * Eigen::Vector2d(gauss(rng), gauss(rng));
      AppendImageMeasurement(*pred, z, &stack);
    }
    EXPECT_EQ(Update(stack, &state).status, EkfStatus::kOk);
    EXPECT_TRUE(CheckHealth(state).ok()) << CheckHealth(state).message;
    nees.push_back(PoseNees(state, truth));
  }
  return nees;
}

void ExpectConsistent(const SimulationOptions& o, const std::string& label) {
  const auto camera = DavisonCamera();
  std::vector<double> sum(kSteps, 0.0);
  for (int s = 0; s < kSeeds; ++s) {
    const std::vector<double> nees = RunOneSeed(o, *camera, 1000 + s);
    for (int k = 0; k < kSteps; ++k) sum[k] += nees[k];
  }
  // Per step, Σ_seeds NEES ~ χ²(dof · seeds): ANEES = that / seeds.
  const double dof = kPoseDof * kSeeds;
  const double lower = core::ChiSquareQuantile((1.0 - kConfidence) / 2.0, dof) / kSeeds;
  const double upper = core::ChiSquareQuantile((1.0 + kConfidence) / 2.0, dof) / kSeeds;
  int inside = 0;
  double mean = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double anees = sum[k] / kSeeds;
    mean += anees / kSteps;
    if (anees >= lower && anees <= upper) ++inside;
  }
  const double fraction_inside = static_cast<double>(inside) / kSteps;
  std::cout << label << ": average pose NEES " << mean << " (dof " << kPoseDof << ", 95 % bounds ["
            << lower << ", " << upper << "] for " << kSeeds << " seeds); " << 100.0 * fraction_inside
            << " % of steps inside\n";
  EXPECT_GT(mean, lower) << label;
  EXPECT_LT(mean, upper) << label;
  // 95 % bounds: about 5 % of steps may fall outside by chance; allow some correlation.
  EXPECT_GE(fraction_inside, 0.85) << label;
}

TEST(EkfConsistency, PoseNeesIsInsideTheChiSquareBoundsWithAllSensors) {
  ExpectConsistent(DefaultSimulation(), "vision + orientation + accelerometer");
}

TEST(EkfConsistency, PoseNeesIsInsideTheChiSquareBoundsWithThePapersNoise) {
  SimulationOptions o = DefaultSimulation();
  o.process = ProcessNoiseOptions();  // 6 m/s³, 9 rad/s²: violent, but the same model
  ExpectConsistent(o, "paper's process noise, all sensors");
}

TEST(EkfConsistency, PoseNeesIsInsideTheChiSquareBoundsWithVisionOnly) {
  SimulationOptions o = DefaultSimulation();
  o.use_inertial = false;
  ExpectConsistent(o, "vision only");
}

}  // namespace
}  // namespace mimic::backend
