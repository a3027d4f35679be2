#include "core/rotation_mean.h"

#include <glog/logging.h>

#include "core/rotation.h"

namespace mimic::core {

void RotationMean::Add(const Eigen::Quaterniond& q) {
  const Eigen::Vector4d wxyz = QuatToWxyz(q);
  sum_wxyz_ += sum_wxyz_.dot(wxyz) < 0.0 ? Eigen::Vector4d(-wxyz) : wxyz;
  ++count_;
}

Eigen::Quaterniond RotationMean::Mean() const {
  CHECK(!empty()) << "RotationMean::Mean of no rotations";
  return QuatFromWxyz(sum_wxyz_).normalized();
}

Eigen::Quaterniond MeanRotation(const std::vector<Eigen::Quaterniond>& rotations) {
  RotationMean mean;
  for (const Eigen::Quaterniond& q : rotations) mean.Add(q);
  return mean.Mean();
}

}  // namespace mimic::core
