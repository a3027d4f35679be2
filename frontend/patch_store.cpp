#include "frontend/patch_store.h"

#include <glog/logging.h>

namespace mimic::frontend {

void PatchStore::Add(int feature_id, const cv::Mat& patch) {
  const bool inserted = patches_.emplace(feature_id, PatchTemplate(patch)).second;
  CHECK(inserted) << "feature " << feature_id << " already has a patch";
}

void PatchStore::Remove(int feature_id) { patches_.erase(feature_id); }

bool PatchStore::Contains(int feature_id) const { return patches_.count(feature_id) > 0; }

const PatchTemplate& PatchStore::Get(int feature_id) const {
  const auto it = patches_.find(feature_id);
  CHECK(it != patches_.end()) << "no patch for feature " << feature_id;
  return it->second;
}

}  // namespace mimic::frontend
