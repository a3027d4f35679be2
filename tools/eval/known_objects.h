#pragma once
// The paper's Fig. 6: the map feature at a known object (markers.yaml "objects") against the
// object's true position, at the frame the feature was promoted to a 3D point and at the end
// of the run. The feature is the one whose map.csv tag is the object's name, or else the
// non-known feature nearest to the object at the end of the run (within a distance).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/alignment.h"
#include "core/markers.h"
#include "tools/common/run_folder.h"

namespace mimic::tools::eval {

struct KnownObjectOptions {
  // A feature farther than this from the object is not taken for it [m]. The paper's object
  // feature ended 0.07 m from the object but was initialized 0.46 m away; 1 m leaves room.
  double max_match_distance_m = 1.0;
};

enum class ObjectMatch { kNone, kTag, kNearest };

struct KnownObjectRow {
  std::string name;
  Eigen::Vector3d p_true_W_m = Eigen::Vector3d::Zero();
  ObjectMatch match = ObjectMatch::kNone;
  std::int64_t feature_id = -1;
  std::int64_t promoted_frame = -1;
  Eigen::Vector3d p_at_promotion_W_m = Eigen::Vector3d::Zero();
  double error_at_promotion_m = 0.0;
  Eigen::Vector3d p_final_W_m = Eigen::Vector3d::Zero();
  double error_final_m = 0.0;
  double final_sigma_m = 0.0;  // sqrt(trace(P)) of the final position, for scale
};

// `map` as in map.csv; `S_RE` maps its positions into the reference frame of the objects
// (identity for alignment "none").
std::vector<KnownObjectRow> ComputeKnownObjects(const std::vector<core::KnownObject>& objects,
                                                const std::vector<MapFeature>& map,
                                                const core::Similarity3& S_RE,
                                                const KnownObjectOptions& options);

std::string ObjectMatchName(ObjectMatch match);  // "none", "tag", "nearest"

}  // namespace mimic::tools::eval
