#pragma once
// Writes sensor.yaml files in EuRoC's format (%YAML:1.0 header, T_BS as {rows, cols, data}),
// so that LoadCameraCalibration / LoadInertialCalibration / LoadOrientationCalibration and
// EuRoC tools read them back. Numbers are written with full precision (they read back as the
// same doubles). Each file is written atomically; errors (a non-finite value, an unwritable
// file) throw core::Error naming the file and key.

#include <string>

#include "core/camera_calibration.h"
#include "core/sensor_calibration.h"

namespace mimic::core {

void WriteCameraSensorYaml(const std::string& path, const CameraCalibration& calib);
void WriteInertialSensorYaml(const std::string& path, const InertialCalibration& calib);
void WriteOrientationSensorYaml(const std::string& path, const OrientationCalibration& calib);

}  // namespace mimic::core
