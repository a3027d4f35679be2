#pragma once
// Which features to measure in this frame, and whether to look for new ones.
//
// MonoSLAM (SceneLib auto_select_n_features) measures at most max_measured_per_frame of the
// visible features, those with the largest innovation uncertainty first (score: trace S):
// where the prediction is least certain a measurement removes the most uncertainty, while a
// feature predicted to within a pixel adds little. Features whose search region would exceed
// max_search_area_px2 are left out (they would be reported "not tried: ellipse too large"), so
// they do not take the place of a searchable one. New features are sought while fewer than
// min_visible_features are visible and fewer than max_initializing_features are being
// initialized.

#include <vector>

#include <opencv2/core.hpp>

#include "frontend/frontend_options.h"
#include "frontend/predicted_measurement.h"

namespace mimic::frontend {

struct SelectionCandidate {
  PredictedMeasurement prediction;
  // The backend's geometric visibility: in front of the camera, and seen from close enough
  // to where its patch was saved (SceneLib also rejects views whose distance ratio or angle
  // from the original differ too much). The image bounds are checked here.
  bool in_view = true;
  // Measured before every other candidate (while it is searchable): the known features while
  // the start is on probation, which they must keep confirming (backend/bootstrap_check.h).
  bool first = false;
};

struct FeatureSelection {
  std::vector<int> to_measure;      // indices into the candidates: `first` ones, then largest trace S first
  std::vector<int> not_searchable;  // visible, but S invalid or the ellipse too large
  int num_visible = 0;              // in view with the predicted patch inside the image
};

FeatureSelection SelectFeaturesToMeasure(const std::vector<SelectionCandidate>& candidates,
                                         const cv::Size& image_size, int patch_size_px,
                                         const SelectionOptions& selection,
                                         const MatchingOptions& matching);

bool ShouldDetectNewFeatures(int num_visible, int num_initializing,
                             const SelectionOptions& selection, const DetectionOptions& detection);

}  // namespace mimic::frontend
