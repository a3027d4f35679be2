#pragma once
// Which way a feature's patch faces: the normal n_W that frontend/patch_warp.h warps with,
// chosen among a fixed fan of hypotheses by how well each one's warp matches the feature
// where it was found.
//
// MonoSLAM assumes the patch faces the camera that detected it (n0, the reversed ray). That
// holds for a wall seen head on and is 35-60° off for the floor seen from standing height or a
// wall seen at the edge of the view, where the wrong normal shears the template as the user
// walks and biases the match by up to 2 px. The hypotheses are n0 and `rings` cones around it,
// at tilts k · max_tilt / rings (k = 1 .. rings), each sampled at `azimuths` directions from
// a horizontal axis. Each matched frame adds every hypothesis's NSSD at the match, the best
// over the 3x3 integer pixels around it: the match was found with the current estimate's
// template, and scoring every hypothesis at that one position would favour it. The estimate
// is the hypothesis with the lowest sum. Views
// close to the detection warp every normal alike, add equal scores and leave the choice to
// the views that tell them apart; exact ties go to n0.

#include <Eigen/Core>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "frontend/frontend_options.h"
#include "frontend/patch_warp.h"

namespace mimic::frontend {

class PatchNormal {
 public:
  // n0_W: unit vector from the feature toward the detecting camera.
  PatchNormal(const Eigen::Vector3d& n0_W, const MatchingOptions& options);

  const std::vector<Eigen::Vector3d>& hypotheses_W() const { return hypotheses_W_; }
  const Eigen::Vector3d& best_W() const { return hypotheses_W_[best_index_]; }
  int best_index() const { return best_index_; }
  const std::vector<double>& score_sums() const { return score_sums_; }

  // Adds one frame's scores, one per hypothesis in hypotheses_W() order (size CHECKed).
  void AddScores(const std::vector<double>& normalized_ssd);

 private:
  std::vector<Eigen::Vector3d> hypotheses_W_;
  std::vector<double> score_sums_;
  int best_index_ = 0;
};

// One frame's scores for AddScores: each hypothesis's warped template against `image`
// (CV_8UC1) around the match uv_px, the lowest NSSD over the 3x3 integer pixels around it.
// A hypothesis whose warp does not exist in this view scores the worst NSSD (4). Empty when
// no hypothesis can be scored (every warp fails or the patch leaves the image): the frame says
// nothing about the normal.
std::vector<double> ScoreNormals(const PatchNormal& normal, const PatchReference& reference,
                                 const core::CameraModel& camera, const Eigen::Vector3d& p_W_m,
                                 const CameraPose& T_WI, const cv::Mat& image,
                                 const Eigen::Vector2d& uv_px, int size_px);

}  // namespace mimic::frontend
