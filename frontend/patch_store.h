#pragma once
// The patches of the map's features, saved at detection (or loaded for known features) and
// prepared once for scoring. Keyed by the map's feature id.

#include <unordered_map>

#include <opencv2/core.hpp>

#include "frontend/patch_template.h"

namespace mimic::frontend {

class PatchStore {
 public:
  // Stores a copy of `patch` (CV_8UC1, square, odd side). CHECKs that the id is new.
  void Add(int feature_id, const cv::Mat& patch);
  void Remove(int feature_id);  // no-op for an unknown id
  bool Contains(int feature_id) const;
  // CHECKs that the id is stored.
  const PatchTemplate& Get(int feature_id) const;
  size_t size() const { return patches_.size(); }

 private:
  std::unordered_map<int, PatchTemplate> patches_;
};

}  // namespace mimic::frontend
