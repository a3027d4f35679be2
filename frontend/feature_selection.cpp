#include "frontend/feature_selection.h"

#include <algorithm>
#include <cmath>

#include "frontend/image_patch.h"
#include "frontend/search_region.h"

namespace mimic::frontend {

FeatureSelection SelectFeaturesToMeasure(const std::vector<SelectionCandidate>& candidates,
                                         const cv::Size& image_size, int patch_size_px,
                                         const SelectionOptions& selection,
                                         const MatchingOptions& matching) {
  FeatureSelection result;
  std::vector<int> searchable;
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const SelectionCandidate& c = candidates[i];
    if (!c.in_view || !c.prediction.h_px.allFinite()) continue;
    const int u = static_cast<int>(std::lround(c.prediction.h_px.x()));
    const int v = static_cast<int>(std::lround(c.prediction.h_px.y()));
    if (!PatchFitsInImage(image_size, u, v, patch_size_px)) continue;
    ++result.num_visible;
    if (!IsValidInnovationCovariance(c.prediction.S_px2) ||
        EllipseAreaPx2(c.prediction.S_px2, matching.search_sigma) > matching.max_search_area_px2) {
      result.not_searchable.push_back(i);
      continue;
    }
    searchable.push_back(i);
  }
  // Stable, so equal scores keep the map's order and the choice is deterministic.
  std::stable_sort(searchable.begin(), searchable.end(), [&](int a, int b) {
    if (candidates[a].first != candidates[b].first) return candidates[a].first;
    return candidates[a].prediction.S_px2.trace() > candidates[b].prediction.S_px2.trace();
  });
  const size_t count = std::min(searchable.size(), static_cast<size_t>(selection.max_measured_per_frame));
  result.to_measure.assign(searchable.begin(), searchable.begin() + count);
  return result;
}

bool ShouldDetectNewFeatures(int num_visible, int num_initializing,
                             const SelectionOptions& selection, const DetectionOptions& detection) {
  return num_visible < selection.min_visible_features &&
         num_initializing < detection.max_initializing_features;
}

}  // namespace mimic::frontend
