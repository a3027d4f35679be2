#pragma once
// The orientation sensor (the paper's InertiaCube3, Table I): the attitude q^OS of its frame S
// in its gravity-aligned reference O, with the Table's errors.
//
// Model, per sample at time t:
//   q_OS_true = q_OW q_WI(t) q_IS, with q_WO = q(yaw_offset_O * e_y);
//   q_OS_noisy = q(delta) (x) q_OS_true, delta = (n_x s_pr, n_y s_yaw, n_z s_pr) in O —
//     white errors about O's horizontal axes (tilt: what the paper calls pitch and roll) and
//     about its vertical (heading: yaw), expressed in O so they do not depend on S's mounting;
//   the reported value is q_OS_noisy's Euler angles R_OS = R_y(a) R_x(b) R_z(c), each rounded
//     to a multiple of resolution_rad, and recomposed.
// Rounding each factor moves the rotation by at most resolution/2 per factor, whatever the
// angles (also at b = +-90 deg, where the decomposition is not unique).

#include <Eigen/Geometry>
#include <vector>

#include "core/samples.h"
#include "core/sensor_calibration.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/random.h"
#include "tools/simulate/sensor_options.h"

namespace mimic::tools::simulate {

// q_WO of the sensor's reference frame.
Eigen::Quaterniond OrientationReference_WO(const OrientationSensorOptions& options);

// The true q_OS at t (no noise, no rounding).
Eigen::Quaterniond TrueOrientation_OS(const MotionModel& motion, const InertialUnitOptions& unit,
                                      double t_s);

// The sensor's reading from the true attitude: noise from `rng`, then rounding.
Eigen::Quaterniond MeasureOrientation(const Eigen::Quaterniond& q_OS_true,
                                      const OrientationSensorOptions& options, Rng* rng);

// Rounds the Euler angles (R_y(a) R_x(b) R_z(c)) of q to multiples of resolution_rad (no-op
// for resolution 0).
Eigen::Quaterniond QuantizeOrientation(const Eigen::Quaterniond& q, double resolution_rad);

// Every reading of the sensor from t = 0 to duration_s at its rate.
std::vector<core::OrientationSample> SimulateOrientationSensor(const MotionModel& motion,
                                                               const InertialUnitOptions& unit,
                                                               double duration_s, Rng* rng);

// What orient0/sensor.yaml records: T_BS = (R_IS, 0) in the body I, the rate and the noise.
// Given the nominal unit, not MountedInertialUnit's, so that a mounting fault stays unrecorded.
core::OrientationCalibration OrientationCalibrationOf(const InertialUnitOptions& unit);

}  // namespace mimic::tools::simulate
