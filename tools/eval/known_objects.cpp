#include "tools/eval/known_objects.h"

#include <algorithm>
#include <cmath>

namespace mimic::tools::eval {

std::string ObjectMatchName(ObjectMatch match) {
  switch (match) {
    case ObjectMatch::kNone: return "none";
    case ObjectMatch::kTag: return "tag";
    case ObjectMatch::kNearest: return "nearest";
  }
  return "unknown";
}

std::vector<KnownObjectRow> ComputeKnownObjects(const std::vector<core::KnownObject>& objects,
                                                const std::vector<MapFeature>& map,
                                                const core::Similarity3& S_RE,
                                                const KnownObjectOptions& options) {
  std::vector<KnownObjectRow> rows;
  for (const core::KnownObject& object : objects) {
    KnownObjectRow row;
    row.name = object.name;
    row.p_true_W_m = object.p_W_m;
    const MapFeature* chosen = nullptr;
    for (const MapFeature& feature : map) {
      if (!feature.tag.empty() && feature.tag == object.name) {
        chosen = &feature;
        row.match = ObjectMatch::kTag;
        break;
      }
    }
    if (chosen == nullptr) {
      double best_m = options.max_match_distance_m;
      for (const MapFeature& feature : map) {
        // Known features define W; they are not estimates of anything.
        if (feature.known) continue;
        const double distance_m = (S_RE.Apply(feature.p_W_m) - object.p_W_m).norm();
        if (distance_m <= best_m) {
          best_m = distance_m;
          chosen = &feature;
          row.match = ObjectMatch::kNearest;
        }
      }
    }
    if (chosen != nullptr) {
      row.feature_id = chosen->id;
      row.promoted_frame = chosen->promoted_frame;
      row.p_at_promotion_W_m = S_RE.Apply(chosen->p_W_at_promotion_m);
      row.error_at_promotion_m = (row.p_at_promotion_W_m - object.p_W_m).norm();
      row.p_final_W_m = S_RE.Apply(chosen->p_W_m);
      row.error_final_m = (row.p_final_W_m - object.p_W_m).norm();
      row.final_sigma_m = S_RE.scale * std::sqrt(std::max(0.0, chosen->P_p_W_m2.trace()));
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace mimic::tools::eval
