#include "tools/simulate/occluder_truth.h"

#include <filesystem>

#include "core/config.h"
#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"
#include "tools/simulate/sample_times.h"

namespace mimic::tools::simulate {

namespace {

constexpr char kFolder[] = "mav0/occluder0";
constexpr char kCsv[] = "data.csv";
constexpr char kYaml[] = "occluder.yaml";
constexpr char kSizeKey[] = "size_m";
constexpr int kColumns = 8;  // t, p (3), q (4)
constexpr int kSizeComponents = 3;

}  // namespace

std::string OccluderTruthDir(const std::string& dataset_dir) { return dataset_dir + "/" + kFolder; }

OccluderTruth SampleOccluderTruth(const OccluderPath& path, double rate_hz, double duration_s) {
  OccluderTruth truth;
  truth.size_m = path.options().size_m;
  for (const core::Timestamp_ns t_ns : SampleTimes_ns(rate_hz, duration_s)) {
    const double t_s = core::NanosecondsToSeconds(t_ns);
    if (!path.PresentAt(t_s)) continue;
    const OccluderPose pose = path.PoseAt(t_s);
    truth.samples.push_back({t_ns, pose.p_WO_m, Eigen::Quaterniond(pose.R_WO).normalized()});
  }
  return truth;
}

void WriteOccluderTruth(const std::string& dataset_dir, const OccluderTruth& truth) {
  const std::string dir = OccluderTruthDir(dataset_dir);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw core::Error(dir + ": cannot create the folder: " + error.message());
  {
    core::AtomicFileWriter csv(dir + "/" + kCsv);
    csv.stream() << "#timestamp [ns],p_WO_x [m],p_WO_y [m],p_WO_z [m],q_WO_w [],q_WO_x [],q_WO_y [],q_WO_z []\n";
    for (const OccluderTruthSample& s : truth.samples) {
      csv.stream() << s.t_ns;
      for (const double v : {s.p_WO_m.x(), s.p_WO_m.y(), s.p_WO_m.z(), s.q_WO.w(), s.q_WO.x(), s.q_WO.y(), s.q_WO.z()}) {
        csv.stream() << "," << core::FormatExact(v);
      }
      csv.stream() << "\n";
    }
    csv.Commit();
  }
  core::AtomicFileWriter yaml(dir + "/" + kYaml);
  yaml.stream() << "%YAML:1.0\n"
                << "# The occluder of the scenario's faults.occluder: a box of this size [m], width (x of O),\n"
                << "# height (y, from the floor) and depth (z); its pose over time is data.csv.\n"
                << kSizeKey << ": [" << core::FormatYamlReal(truth.size_m.x()) << ", "
                << core::FormatYamlReal(truth.size_m.y()) << ", " << core::FormatYamlReal(truth.size_m.z()) << "]\n";
  yaml.Commit();
}

OccluderTruth ReadOccluderTruth(const std::string& dataset_dir) {
  const std::string dir = OccluderTruthDir(dataset_dir);
  OccluderTruth truth;
  const core::ConfigFile file = core::ConfigFile::Open(dir + "/" + kYaml);
  truth.size_m = file.Root().RequireVector(kSizeKey, kSizeComponents, core::Range::Positive());
  file.CheckAllKeysUsed();
  core::TableReader csv(dir + "/" + kCsv, ',');
  while (csv.Next()) {
    csv.RequireFields(kColumns);
    OccluderTruthSample s;
    s.t_ns = csv.Int64(0);
    s.p_WO_m = Eigen::Vector3d(csv.Double(1), csv.Double(2), csv.Double(3));
    s.q_WO = Eigen::Quaterniond(csv.Double(4), csv.Double(5), csv.Double(6), csv.Double(7));
    truth.samples.push_back(s);
  }
  return truth;
}

}  // namespace mimic::tools::simulate
