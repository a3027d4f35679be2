#pragma once
// The mean of a set of rotations, as the filter takes it for the orientation sensor's
// alignment R^WO (backend/estimator.cpp) and mimic_refine for the same alignment over a whole
// run (tools/refine/sensor_alignment.h): one algorithm, so the two agree.
//
// The mean is the normalized sum of the rotations' quaternions (w, x, y, z), each added with
// the sign that puts it in the running sum's hemisphere (q and −q are one rotation; the first
// one added fixes the hemisphere): the unit q nearest to them all in quaternion space (it
// maximizes q · Σ q_k, so minimizes Σ |q − q_k|²). For two rotations it is exactly their
// midpoint on the geodesic, for a set symmetric about a rotation that rotation; for the few
// degrees the per-reading alignments spread, it and the other usual means (the rotation
// matrices' chordal mean, the geodesic one) differ by far less than the spread.
// Readings arrive one at a time (the filter averages while its alignment window lasts), so the
// sum is kept and the mean read at any point.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace mimic::core {

class RotationMean {
 public:
  // `q` need not be unit (it is added as given; the callers' alignments are unit).
  void Add(const Eigen::Quaterniond& q);
  int count() const { return count_; }
  bool empty() const { return count_ == 0; }
  // The mean so far, unit. Must not be called while empty (a bug upstream: checked).
  Eigen::Quaterniond Mean() const;

 private:
  Eigen::Vector4d sum_wxyz_ = Eigen::Vector4d::Zero();
  int count_ = 0;
};

// RotationMean over `rotations` in their order; `rotations` must not be empty (checked).
Eigen::Quaterniond MeanRotation(const std::vector<Eigen::Quaterniond>& rotations);

}  // namespace mimic::core
