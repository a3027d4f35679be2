#include "frontend/patch_store.h"

#include <utility>

#include <glog/logging.h>

namespace mimic::frontend {

void PatchStore::Add(int feature_id, const cv::Mat& patch, std::optional<PatchWarpRecord> warp) {
  const bool inserted =
      patches_.emplace(feature_id, Entry{PatchTemplate(patch), std::move(warp)}).second;
  CHECK(inserted) << "feature " << feature_id << " already has a patch";
}

void PatchStore::Remove(int feature_id) { patches_.erase(feature_id); }

bool PatchStore::Contains(int feature_id) const { return patches_.count(feature_id) > 0; }

const PatchStore::Entry& PatchStore::Find(int feature_id) const {
  const auto it = patches_.find(feature_id);
  CHECK(it != patches_.end()) << "no patch for feature " << feature_id;
  return it->second;
}

PatchStore::Entry& PatchStore::Find(int feature_id) {
  return const_cast<Entry&>(static_cast<const PatchStore&>(*this).Find(feature_id));
}

const PatchTemplate& PatchStore::Get(int feature_id) const { return Find(feature_id).patch; }

const PatchWarpRecord* PatchStore::Warp(int feature_id) const {
  const Entry& entry = Find(feature_id);
  return entry.warp ? &*entry.warp : nullptr;
}

PatchWarpRecord* PatchStore::MutableWarp(int feature_id) {
  Entry& entry = Find(feature_id);
  return entry.warp ? &*entry.warp : nullptr;
}

}  // namespace mimic::frontend
