#include "tools/common/run_folder.h"

#include "robot/command_log.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include "core/error.h"
#include "core/number_format.h"
#include "core/text_table.h"
#include "tools/common/json_file.h"
#include "tools/common/smoother_csv.h"

namespace mimic::tools {

namespace fs = std::filesystem;

namespace {

const char* const kTrajectoryFile = "trajectory.tum";
const char* const kMapFile = "map.csv";
const char* const kTimingFile = "timing.csv";
const char* const kPoseCovarianceFile = "pose_covariance.csv";
const char* const kTracksFile = "tracks.csv";
const char* const kCommandsFile = "commands.csv";
const char* const kSummaryFile = "summary.json";
const char* const kTimeOffsetFile = "time_offset.csv";

const char* const kMapHeader =
    "#feature_id,x_W [m],y_W [m],z_W [m],"
    "P_xx [m^2],P_xy [m^2],P_xz [m^2],P_yx [m^2],P_yy [m^2],P_yz [m^2],"
    "P_zx [m^2],P_zy [m^2],P_zz [m^2],known,first_frame,promoted_frame,"
    "x0_W [m],y0_W [m],z0_W [m],tag,u0 [px],v0 [px]";
constexpr int kMapColumns = 22;
// map.csv files written before the detection pixel (u0, v0) was recorded end at the tag.
constexpr int kMapColumnsWithoutPixel = 20;
constexpr int kMapPixelColumn = 20;
const char* const kPoseCovarianceHeader =
    "#timestamp [ns],"
    "Pp_xx [m^2],Pp_xy [m^2],Pp_xz [m^2],Pp_yx [m^2],Pp_yy [m^2],Pp_yz [m^2],"
    "Pp_zx [m^2],Pp_zy [m^2],Pp_zz [m^2],"
    "Pth_xx [rad^2],Pth_xy [rad^2],Pth_xz [rad^2],Pth_yx [rad^2],Pth_yy [rad^2],"
    "Pth_yz [rad^2],Pth_zx [rad^2],Pth_zy [rad^2],Pth_zz [rad^2]";
constexpr int kPoseCovarianceColumns = 19;
const char* const kTracksHeader = "#frame,timestamp [ns],feature_id,u [px],v [px],status";
constexpr int kTracksColumns = 6;
// timing.csv: fixed leading columns, then one "<stage>_ms" column per stage, then total_ms.
const char* const kTimingLeadingColumns[] = {"frame", "timestamp [ns]", "features_in_map",
                                             "features_measured"};
constexpr int kTimingLeading = 4;
const char* const kStageSuffix = "_ms";
const char* const kTotalColumn = "total_ms";
// A covariance is symmetric up to the rounding of whoever computed it; beyond this relative
// asymmetry the row is corrupt (or written in the wrong order).
constexpr double kSymmetryTolerance = 1e-6;

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

void RequireColumns(const core::TableReader& reader, int n) {
  if (reader.size() != n) {
    reader.Fail("row has " + std::to_string(reader.size()) + " fields, expected " +
                std::to_string(n));
  }
}

int ReadCount(const core::TableReader& reader, int column) {
  const std::int64_t value = reader.Int64(column);
  if (value < 0 || value > std::numeric_limits<int>::max()) {
    reader.Fail("column " + std::to_string(column + 1) + ": count " + std::to_string(value) +
                " is out of range");
  }
  return static_cast<int>(value);
}

bool ReadFlag(const core::TableReader& reader, int column) {
  const std::int64_t value = reader.Int64(column);
  if (value != 0 && value != 1) {
    reader.Fail("column " + std::to_string(column + 1) + ": flag must be 0 or 1, got " +
                std::to_string(value));
  }
  return value == 1;
}

// A number that may be "nan" (e.g. the projection of a feature behind the camera).
double ReadDoubleOrNan(const core::TableReader& reader, int column) {
  if (reader.String(column) == "nan") return std::numeric_limits<double>::quiet_NaN();
  return reader.Double(column);
}

// A symmetric 3x3 matrix from 9 row-major columns starting at `first`.
Eigen::Matrix3d ReadCovariance(const core::TableReader& reader, int first, const char* what) {
  Eigen::Matrix3d P;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) P(row, col) = reader.Double(first + row * 3 + col);
  }
  const double scale = P.cwiseAbs().maxCoeff();
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * scale) {
    reader.Fail(std::string(what) + " covariance is not symmetric");
  }
  if (P.diagonal().minCoeff() < 0.0) {
    reader.Fail(std::string(what) + " covariance has a negative variance");
  }
  return P;
}

void WriteMatrix(std::ostream& out, const Eigen::Matrix3d& P) {
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) out << ',' << core::FormatExact(P(row, col));
  }
}

void WriteVector(std::ostream& out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) out << ',' << core::FormatExact(v(i));
}

void RequireCsvSafe(const std::string& path, const std::string& text, const std::string& what) {
  if (text.find_first_of(",\n\r") != std::string::npos || Trim(text) != text) {
    core::ThrowFileError(path, what + " '" + text +
                                   "' must not contain commas, line breaks or surrounding spaces");
  }
}

void RequireFile(const std::string& dir, const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    core::ThrowFileError(path, "missing from the run folder " + dir);
  }
}

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::vector<std::string> SplitHeader(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const auto end = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return fields;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() > suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string RunFolderLayout::Trajectory() const { return (fs::path(root_) / kTrajectoryFile).string(); }
std::string RunFolderLayout::Map() const { return (fs::path(root_) / kMapFile).string(); }
std::string RunFolderLayout::Timing() const { return (fs::path(root_) / kTimingFile).string(); }
std::string RunFolderLayout::TimeOffset() const {
  return (fs::path(root_) / kTimeOffsetFile).string();
}

std::string RunFolderLayout::PoseCovariance() const {
  return (fs::path(root_) / kPoseCovarianceFile).string();
}
std::string RunFolderLayout::Tracks() const { return (fs::path(root_) / kTracksFile).string(); }
std::string RunFolderLayout::Commands() const { return (fs::path(root_) / kCommandsFile).string(); }
std::string RunFolderLayout::Summary() const { return (fs::path(root_) / kSummaryFile).string(); }
std::string RunFolderLayout::Consistency() const {
  return (fs::path(root_) / "consistency.csv").string();
}
std::string RunFolderLayout::Smoother() const { return (fs::path(root_) / "smoother.csv").string(); }

std::string TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kMatched: return "matched";
    case TrackStatus::kFailed: return "failed";
    case TrackStatus::kNotTried: return "not_tried";
    case TrackStatus::kRejected: return "rejected";
  }
  return "unknown";
}

// ---- map.csv --------------------------------------------------------------------------------

std::vector<MapFeature> ReadMapCsv(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<MapFeature> map;
  while (reader.Next()) {
    if (reader.size() != kMapColumnsWithoutPixel) RequireColumns(reader, kMapColumns);
    MapFeature feature;
    feature.id = reader.Int64(0);
    for (const MapFeature& other : map) {
      if (other.id == feature.id) reader.Fail("feature id " + std::to_string(feature.id) + " repeats");
    }
    feature.p_W_m = Eigen::Vector3d(reader.Double(1), reader.Double(2), reader.Double(3));
    feature.P_p_W_m2 = ReadCovariance(reader, 4, "feature position");
    feature.known = ReadFlag(reader, 13);
    feature.first_frame = reader.Int64(14);
    feature.promoted_frame = reader.Int64(15);
    if (feature.promoted_frame < feature.first_frame) {
      reader.Fail("promoted_frame " + std::to_string(feature.promoted_frame) +
                  " is before first_frame " + std::to_string(feature.first_frame));
    }
    feature.p_W_at_promotion_m = Eigen::Vector3d(reader.Double(16), reader.Double(17), reader.Double(18));
    feature.tag = reader.String(19);
    if (reader.size() == kMapColumns) {
      feature.first_uv_px = Eigen::Vector2d(ReadDoubleOrNan(reader, kMapPixelColumn),
                                            ReadDoubleOrNan(reader, kMapPixelColumn + 1));
    }
    map.push_back(feature);
  }
  return map;
}

void WriteMapCsv(const std::string& path, const std::vector<MapFeature>& map) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << kMapHeader << '\n';
  for (const MapFeature& feature : map) {
    RequireCsvSafe(path, feature.tag, "feature tag");
    out << feature.id;
    WriteVector(out, feature.p_W_m);
    WriteMatrix(out, feature.P_p_W_m2);
    out << ',' << (feature.known ? 1 : 0) << ',' << feature.first_frame << ','
        << feature.promoted_frame;
    WriteVector(out, feature.p_W_at_promotion_m);
    out << ',' << feature.tag;
    for (int i = 0; i < 2; ++i) {
      const double uv_px = feature.first_uv_px[i];
      out << ',' << (std::isnan(uv_px) ? "nan" : core::FormatExact(uv_px));
    }
    out << '\n';
  }
  writer.Commit();
}

// ---- pose_covariance.csv ---------------------------------------------------------------------

std::vector<PoseCovariance> ReadPoseCovarianceCsv(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<PoseCovariance> rows;
  while (reader.Next()) {
    RequireColumns(reader, kPoseCovarianceColumns);
    PoseCovariance row;
    row.t_ns = reader.Int64(0);
    if (!rows.empty() && row.t_ns < rows.back().t_ns) {
      reader.Fail("timestamp " + std::to_string(row.t_ns) + " goes backwards");
    }
    row.P_p_W_m2 = ReadCovariance(reader, 1, "position");
    row.P_theta_W_rad2 = ReadCovariance(reader, 10, "orientation");
    rows.push_back(row);
  }
  return rows;
}

void WritePoseCovarianceCsv(const std::string& path, const std::vector<PoseCovariance>& rows) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << kPoseCovarianceHeader << '\n';
  for (const PoseCovariance& row : rows) {
    out << row.t_ns;
    WriteMatrix(out, row.P_p_W_m2);
    WriteMatrix(out, row.P_theta_W_rad2);
    out << '\n';
  }
  writer.Commit();
}

// ---- timing.csv -----------------------------------------------------------------------------

RunTiming ReadTimingCsv(const std::string& path) {
  RunTiming timing;
  {
    // The header names the stages, so it is read here rather than skipped as a comment.
    std::ifstream in(path);
    if (!in.is_open()) core::ThrowFileError(path, "cannot open file");
    std::string line;
    std::getline(in, line);
    line = Trim(line);
    if (line.empty() || line[0] != '#') {
      core::ThrowFileLineError(path, 1, "expected the header line '#frame,timestamp [ns],...'");
    }
    const std::vector<std::string> fields = SplitHeader(line.substr(1));
    const int n = static_cast<int>(fields.size());
    if (n < kTimingLeading + 1) {
      core::ThrowFileLineError(path, 1, "header has " + std::to_string(n) +
                                            " columns, expected at least " +
                                            std::to_string(kTimingLeading + 1));
    }
    for (int i = 0; i < kTimingLeading; ++i) {
      if (fields[i] != kTimingLeadingColumns[i]) {
        core::ThrowFileLineError(path, 1, "header column " + std::to_string(i + 1) + " is '" +
                                              fields[i] + "', expected '" +
                                              kTimingLeadingColumns[i] + "'");
      }
    }
    if (fields.back() != kTotalColumn) {
      core::ThrowFileLineError(path, 1, "last header column is '" + fields.back() +
                                            "', expected '" + kTotalColumn + "'");
    }
    for (int i = kTimingLeading; i + 1 < n; ++i) {
      if (!EndsWith(fields[i], kStageSuffix)) {
        core::ThrowFileLineError(path, 1, "header column " + std::to_string(i + 1) + " '" +
                                              fields[i] + "' is not a stage time '<name>_ms'");
      }
      timing.stage_names.push_back(
          fields[i].substr(0, fields[i].size() - std::string(kStageSuffix).size()));
    }
  }
  core::TableReader reader(path, ',');
  const int columns = kTimingLeading + static_cast<int>(timing.stage_names.size()) + 1;
  while (reader.Next()) {
    RequireColumns(reader, columns);
    FrameTiming frame;
    frame.frame = reader.Int64(0);
    frame.t_ns = reader.Int64(1);
    frame.features_in_map = ReadCount(reader, 2);
    frame.features_measured = ReadCount(reader, 3);
    for (std::size_t s = 0; s < timing.stage_names.size(); ++s) {
      frame.stage_ms.push_back(reader.Double(kTimingLeading + static_cast<int>(s)));
    }
    frame.total_ms = reader.Double(columns - 1);
    if (frame.total_ms < 0.0) reader.Fail("total_ms is negative");
    if (!timing.frames.empty() && frame.t_ns < timing.frames.back().t_ns) {
      reader.Fail("timestamp " + std::to_string(frame.t_ns) + " goes backwards");
    }
    timing.frames.push_back(frame);
  }
  return timing;
}

void WriteTimingCsv(const std::string& path, const RunTiming& timing) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << '#';
  for (int i = 0; i < kTimingLeading; ++i) out << (i > 0 ? "," : "") << kTimingLeadingColumns[i];
  for (const std::string& stage : timing.stage_names) {
    RequireCsvSafe(path, stage, "stage name");
    out << ',' << stage << kStageSuffix;
  }
  out << ',' << kTotalColumn << '\n';
  for (const FrameTiming& frame : timing.frames) {
    if (frame.stage_ms.size() != timing.stage_names.size()) {
      core::ThrowFileError(path, "frame " + std::to_string(frame.frame) + " has " +
                                     std::to_string(frame.stage_ms.size()) + " stage times for " +
                                     std::to_string(timing.stage_names.size()) + " stages");
    }
    out << frame.frame << ',' << frame.t_ns << ',' << frame.features_in_map << ','
        << frame.features_measured;
    for (const double ms : frame.stage_ms) out << ',' << core::FormatExact(ms);
    out << ',' << core::FormatExact(frame.total_ms) << '\n';
  }
  writer.Commit();
}

// ---- tracks.csv -----------------------------------------------------------------------------

std::vector<TrackObservation> ReadTracksCsv(const std::string& path) {
  core::TableReader reader(path, ',');
  std::vector<TrackObservation> tracks;
  while (reader.Next()) {
    RequireColumns(reader, kTracksColumns);
    TrackObservation track;
    track.frame = reader.Int64(0);
    track.t_ns = reader.Int64(1);
    track.feature_id = reader.Int64(2);
    track.u_px = ReadDoubleOrNan(reader, 3);
    track.v_px = ReadDoubleOrNan(reader, 4);
    const std::string& status = reader.String(5);
    if (status == "matched") {
      track.status = TrackStatus::kMatched;
    } else if (status == "failed") {
      track.status = TrackStatus::kFailed;
    } else if (status == "not_tried") {
      track.status = TrackStatus::kNotTried;
    } else if (status == "rejected") {
      track.status = TrackStatus::kRejected;
    } else {
      reader.Fail("status '" + status + "' is not one of matched, failed, not_tried, rejected");
    }
    if (track.status == TrackStatus::kMatched && !(std::isfinite(track.u_px) && std::isfinite(track.v_px))) {
      reader.Fail("a matched feature needs a finite image position");
    }
    tracks.push_back(track);
  }
  return tracks;
}

void WriteTracksCsv(const std::string& path, const std::vector<TrackObservation>& tracks) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << kTracksHeader << '\n';
  for (const TrackObservation& track : tracks) {
    out << track.frame << ',' << track.t_ns << ',' << track.feature_id << ','
        << (std::isnan(track.u_px) ? "nan" : core::FormatExact(track.u_px)) << ','
        << (std::isnan(track.v_px) ? "nan" : core::FormatExact(track.v_px)) << ','
        << TrackStatusName(track.status) << '\n';
  }
  writer.Commit();
}

// ---- summary.json ---------------------------------------------------------------------------

void WriteSummaryJson(const std::string& path, const RunSummary& summary) {
  Json document = Json::object();
  for (const auto& [key, value] : summary.text) document[key] = value;
  for (const auto& [key, value] : summary.numbers) document[key] = value;
  WriteJsonFile(path, std::move(document));
}

// ---- the folder -----------------------------------------------------------------------------

RunFolder ReadRunFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) core::ThrowFileError(dir, "run folder does not exist");
  const RunFolderLayout layout(dir);
  for (const std::string& path : {layout.Trajectory(), layout.Map(), layout.Timing()}) {
    RequireFile(dir, path);
  }
  RunFolder run;
  run.trajectory = core::ReadTumTrajectory(layout.Trajectory());
  if (run.trajectory.empty()) core::ThrowFileError(layout.Trajectory(), "has no pose");
  run.map = ReadMapCsv(layout.Map());
  run.timing = ReadTimingCsv(layout.Timing());
  if (Exists(layout.PoseCovariance())) {
    run.pose_covariance = ReadPoseCovarianceCsv(layout.PoseCovariance());
  }
  if (Exists(layout.Tracks())) run.tracks = ReadTracksCsv(layout.Tracks());
  if (Exists(layout.Commands())) run.commands = robot::ReadCommandsCsv(layout.Commands());
  return run;
}

void WriteRunFolder(const std::string& dir, const RunFolder& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) core::ThrowFileError(dir, "cannot create the run folder: " + ec.message());
  const RunFolderLayout layout(dir);
  core::WriteTumTrajectory(layout.Trajectory(), run.trajectory);
  WriteMapCsv(layout.Map(), run.map);
  WriteTimingCsv(layout.Timing(), run.timing);
  if (run.pose_covariance) WritePoseCovarianceCsv(layout.PoseCovariance(), *run.pose_covariance);
  WriteTracksCsv(layout.Tracks(), run.tracks);
  robot::WriteCommandsCsv(layout.Commands(), run.commands);
  WriteSummaryJson(layout.Summary(), run.summary);
  if (run.consistency) WriteConsistencyCsv(layout.Consistency(), *run.consistency);
  if (run.smoother_updates) WriteSmootherCsv(layout.Smoother(), *run.smoother_updates);
  if (run.time_offset) WriteTimeOffsetCsv(layout.TimeOffset(), *run.time_offset);
}

}  // namespace mimic::tools
