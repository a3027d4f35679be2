#pragma once
// What the filter predicts for one feature (or one depth particle) in the current image: the
// pixel h and the 2x2 innovation covariance S = H P H^T + R, both in distorted pixels
// (OpenCV's pixel convention, core/camera.h). The backend computes them; the frontend only
// uses them to decide where to search and how to weight particles.

#include <Eigen/Core>

namespace mimic::frontend {

struct PredictedMeasurement {
  Eigen::Vector2d h_px = Eigen::Vector2d::Zero();
  Eigen::Matrix2d S_px2 = Eigen::Matrix2d::Identity();
};

}  // namespace mimic::frontend
