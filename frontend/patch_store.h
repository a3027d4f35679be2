#pragma once
// The patches of the map's features, saved at detection (or loaded for known features) and
// prepared once for scoring. Keyed by the map's feature id.

#include <optional>
#include <unordered_map>

#include <opencv2/core.hpp>

#include "frontend/patch_template.h"
#include "frontend/patch_normal.h"
#include "frontend/patch_warp.h"

namespace mimic::frontend {

// What warping needs of a feature: its detection record and its normal's estimate.
struct PatchWarpRecord {
  PatchReference reference;
  PatchNormal normal;
};

class PatchStore {
 public:
  // Stores a copy of `patch` (CV_8UC1, square, odd side) and, for warping, what its detection
  // saw (frontend/patch_warp.h). CHECKs that the id is new.
  void Add(int feature_id, const cv::Mat& patch,
           std::optional<PatchWarpRecord> warp = std::nullopt);
  void Remove(int feature_id);  // no-op for an unknown id
  bool Contains(int feature_id) const;
  // CHECKs that the id is stored.
  const PatchTemplate& Get(int feature_id) const;
  // The feature's warp record; null when it has none (known features, warping off). CHECKs
  // that the id is stored.
  const PatchWarpRecord* Warp(int feature_id) const;
  PatchWarpRecord* MutableWarp(int feature_id);
  size_t size() const { return patches_.size(); }

 private:
  struct Entry {
    PatchTemplate patch;
    std::optional<PatchWarpRecord> warp;
  };
  const Entry& Find(int feature_id) const;
  Entry& Find(int feature_id);
  std::unordered_map<int, Entry> patches_;
};

}  // namespace mimic::frontend
