#pragma once
// The occluder's ground truth in a dataset (faults.occluder; docs/simulator.md):
//
//   DATASET/mav0/occluder0/data.csv      #timestamp [ns],p_WO_x [m],p_WO_y [m],p_WO_z [m],
//                                        q_WO_w [],q_WO_x [],q_WO_y [],q_WO_z []
//   DATASET/mav0/occluder0/occluder.yaml size_m: [width, height, depth] of the box
//
// O is the box's centre, x across, y up, z its facing direction (occluder_options.h): a point
// p_O of the box with |p_O| <= size_m / 2 per axis is at p_W = R_WO p_O + p_WO. The rows are
// at the ground truth's rate, for the samples while the occluder is in the room.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/time.h"
#include "tools/simulate/occluder_path.h"

namespace mimic::tools::simulate {

struct OccluderTruthSample {
  core::Timestamp_ns t_ns = 0;
  Eigen::Vector3d p_WO_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();
};

struct OccluderTruth {
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::vector<OccluderTruthSample> samples;
};

// The occluder's folder in a dataset.
std::string OccluderTruthDir(const std::string& dataset_dir);

// The samples of `path` at rate_hz from 0 to duration_s, those while it is in the room.
OccluderTruth SampleOccluderTruth(const OccluderPath& path, double rate_hz, double duration_s);

// Writes both files (each atomically); throws core::Error naming the file.
void WriteOccluderTruth(const std::string& dataset_dir, const OccluderTruth& truth);

// Reads them back; throws core::Error naming the file and line.
OccluderTruth ReadOccluderTruth(const std::string& dataset_dir);

}  // namespace mimic::tools::simulate
