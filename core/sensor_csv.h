#pragma once
// The sensor tables of a dataset (EuRoC's CSV format, docs/design.md "Data on disk"):
//   cam0/data.csv      #timestamp [ns],filename                 (filename = <t_ns>.png)
//   imu0/data.csv      #timestamp [ns],w_RS_S_x [rad s^-1],...,a_RS_S_z [m s^-2]
//   orient0/data.csv   #timestamp [ns],q_w,q_x,q_y,q_z          (q^OS, Hamilton)
// and the writer of EuRoC's ground-truth table (its reader is ReadEurocGroundTruth).
//
// Readers throw core::Error naming file and line on a missing file, a row with the wrong
// number of fields, a non-numeric or non-finite value, or a timestamp that does not increase
// strictly. Writers write full precision, through a temporary renamed into place.

#include <string>
#include <vector>

#include "core/camera_frame_ref.h"
#include "core/samples.h"
#include "core/sensor_ranges.h"
#include "core/trajectory.h"

namespace mimic::core {

// Every row names an image in `image_dir` called after its timestamp (EuRoC's convention; a
// different name means the columns are out of step), and that image must exist. The images
// are not decoded.
std::vector<CameraFrameRef> ReadCameraIndex(const std::string& csv_path,
                                            const std::string& image_dir);
// Writes the rows "t_ns,<file name of ref.path>".
void WriteCameraIndex(const std::string& csv_path, const std::vector<CameraFrameRef>& frames);

// Every reading must be within `ranges` (core/sensor_ranges.h); an error names the line.
std::vector<InertialSample> ReadInertialCsv(const std::string& path, const SensorRanges& ranges);
void WriteInertialCsv(const std::string& path, const std::vector<InertialSample>& samples);

// Quaternions must have unit norm to within the sensor's printing precision; they are
// normalized on reading, unless `normalize` is false: a recording (mimic_teleop --record)
// holds the quaternions exactly as the estimator used them, already normalized, and
// normalizing again could change their last bits (docs/teleop.md, "Exact replay").
std::vector<OrientationSample> ReadOrientationCsv(const std::string& path, bool normalize = true);
void WriteOrientationCsv(const std::string& path, const std::vector<OrientationSample>& samples);

// state_groundtruth_estimate0/data.csv with EuRoC's 17 columns and header.
void WriteEurocGroundTruthCsv(const std::string& path,
                              const std::vector<EurocGroundTruthSample>& samples);

}  // namespace mimic::core
