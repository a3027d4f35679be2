#include "tools/eval/trajectory_input.h"

#include "core/error.h"
#include "core/text_table.h"

namespace mimic::tools::eval {

namespace {

constexpr int kTumFields = 8;
constexpr int kKittiFields = 12;
constexpr int kEurocFields = 17;

}  // namespace

TrajectoryFormat ParseTrajectoryFormat(const std::string& text) {
  if (text == "auto") return TrajectoryFormat::kAuto;
  if (text == "tum") return TrajectoryFormat::kTum;
  if (text == "kitti") return TrajectoryFormat::kKitti;
  if (text == "euroc") return TrajectoryFormat::kEuroc;
  throw core::Error("trajectory format '" + text + "' is not one of auto, tum, kitti, euroc");
}

std::string TrajectoryFormatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kAuto: return "auto";
    case TrajectoryFormat::kTum: return "tum";
    case TrajectoryFormat::kKitti: return "kitti";
    case TrajectoryFormat::kEuroc: return "euroc";
  }
  return "unknown";
}

TrajectoryFormat DetectTrajectoryFormat(const std::string& path) {
  // The comma-separated reading of the first row tells EuRoC apart; TUM and KITTI rows have
  // no comma, so they split into one field that way.
  core::TableReader csv(path, ',');
  if (!csv.Next()) core::ThrowFileError(path, "has no data row, so its format is unknown");
  if (csv.size() == kEurocFields) return TrajectoryFormat::kEuroc;
  core::TableReader text(path, ' ');
  text.Next();
  if (csv.size() == 1 && text.size() == kTumFields) return TrajectoryFormat::kTum;
  if (csv.size() == 1 && text.size() == kKittiFields) return TrajectoryFormat::kKitti;
  text.Fail("first row has " + std::to_string(csv.size() > 1 ? csv.size() : text.size()) +
            (csv.size() > 1 ? " comma-separated" : " whitespace-separated") +
            " fields: not TUM (8), KITTI (12) or EuRoC (17 comma-separated)");
}

LoadedTrajectory LoadTrajectory(const std::string& path, TrajectoryFormat format) {
  LoadedTrajectory loaded;
  loaded.path = path;
  loaded.format = format == TrajectoryFormat::kAuto ? DetectTrajectoryFormat(path) : format;
  switch (loaded.format) {
    case TrajectoryFormat::kTum: loaded.poses = core::ReadTumTrajectory(path); break;
    case TrajectoryFormat::kKitti: loaded.poses = core::ReadKittiTrajectory(path, kKittiPeriod_ns); break;
    case TrajectoryFormat::kEuroc: loaded.poses = core::PosesOf(core::ReadEurocGroundTruth(path)); break;
    case TrajectoryFormat::kAuto: break;
  }
  if (loaded.poses.empty()) core::ThrowFileError(path, "has no pose");
  return loaded;
}

}  // namespace mimic::tools::eval
