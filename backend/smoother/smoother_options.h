#pragma once
// The smoother's options (the `smoother:` section of the config, docs/smoother.md), with the
// residual noises taken from the filter's own (FilterOptions): the smoother weighs every
// measurement exactly as the filter does, so the two can be compared.

#include <Eigen/Core>

#include "backend/filter_options.h"
#include "backend/orientation_noise.h"
#include "core/config.h"

namespace mimic::backend::smoother {

// A new keyframe is taken when the tracked features moved far enough in the image since the
// last one, or when too long has passed; never sooner than min_interval_s. Both intervals are
// compared with 1 ms of slack (frame stamps are rounded to the nanosecond: six 30 Hz periods
// may come out 1 ns short of 0.2 s).
struct KeyframeSelectionOptions {
  double min_parallax_px = 12.0;  // median displacement of the features matched in both
  double min_interval_s = 0.1;    // no keyframe sooner than this after the last one
  double max_interval_s = 0.15;   // a keyframe at the latest after this (> 5 per second)
};

// The noise of each residual, from the filter's measurement and process noise.
struct ResidualNoise {
  double sigma_pixel_px = 1.0;
  // Σ_θ^W of the orientation residual [rad²]: the filter's orientation sensor model
  // (orientation_noise.h) turned into a rotation-vector covariance once, by WithFilterNoise;
  // the default is that of the filter's default noise (the paper's isotropic R_q).
  Eigen::Matrix3d orientation_covariance_W_rad2 =
      OrientationErrorCovariance_W(MeasurementNoiseOptions{});
  double sigma_accel_mps2 = 0.5;
  double sigma_bias_rate_mps3 = 1.0e-5;
  double sigma_gyro_radps = 0.05;  // per gyroscope sample, on each axis (the filter's R_w)
  double gravity_mps2 = 9.81;
  double huber_sigma = 2.0;  // reprojection residuals beyond this many σ count linearly
  bool use_orientation = true;
  bool use_accelerometer = true;
  bool use_gyroscope = true;
};

// The first keyframe's prior: the filter's pose covariance there (with a floor, since the
// filter may start exactly known), and its start sigmas for velocity, bias and alignment.
struct StartPriorOptions {
  double min_sigma_position_m = 1.0e-3;
  double min_sigma_orientation_rad = 1.0e-3;
  double sigma_velocity_mps = 0.1;    // filter.initial_sigma_velocity_mps
  double sigma_bias_mps2 = 0.1;       // filter.initial_sigma_bias_mps2
  double sigma_alignment_rad = 0.01;  // filter.initial_sigma_alignment_rad (0: R^WO held fixed)
  // The camera calibration's relative 1σ error of the focal lengths: the smoother estimates
  // f = s f̂ with the prior s = 1 ± this (smoother.sigma_focal_scale; 0: s held at 1).
  double sigma_focal_scale = 0.002;
};

struct SolverOptions {
  int max_iterations = 10;
  double max_solve_time_s = 0.03;
  int num_threads = 1;
  bool sparse = false;  // SPARSE_SCHUR (batch) instead of DENSE_SCHUR (window)
};

// The consistency monitor (consistency_monitor.h).
struct ConsistencyOptions {
  int window_keyframes = 8;              // settled keyframes pooled in the NEES test
  double nis_window_s = 2.0;             // the filter's innovations pooled over this time
  double doubtful_probability = 0.99;    // a statistic above this χ² quantile: doubtful
  double inconsistent_probability = 0.9999;  // above this one: inconsistent
  int min_window_keyframes = 3;          // no verdict on NEES before this many settled
  bool check_features = true;            // pool shared features' NEES with the pose's
  int min_feature_observations = 4;      // ... of the features the window matched this often
  // The calibration test's verdict waits until the measurements have removed this fraction of
  // the calibration's variance σ_s² (1 − Var(s)/σ_s²; consistency_monitor.h).
  double min_calibration_information = 0.05;
};

struct SmootherOptions {
  int window_keyframes = 8;  // keyframes optimized together; older ones are marginalized
  KeyframeSelectionOptions keyframes;
  ResidualNoise noise;
  StartPriorOptions start_prior;
  SolverOptions solver;
  double marginalization_eigenvalue_floor = 1.0e-12;  // relative; smaller = unobserved
  int min_observations = 2;  // keyframes that must see a point before it enters
  // Keyframes waiting for the smoother thread, those waiting for R^WO included (when full, no
  // new keyframe is taken; before the alignment the waiting ones are dropped instead).
  int queue_capacity = 32;
  ConsistencyOptions consistency;
  // R^WO a rotation about the vertical only: W's y is the vertical (the filter's g^W = (0, −g,
  // 0)) and the orientation sensor's reference O is gravity-aligned (the InertiaCube3's is), so
  // any tilt in the estimated R̂^WO is an error. The smoother then starts from R̂^WO's rotation
  // about the vertical (AlignmentForSmoother) and corrects its yaw only.
  bool alignment_yaw_only = true;
};

// R̂^WO as the smoother uses it: `q_WO`, or its rotation about the vertical when
// o.alignment_yaw_only.
Eigen::Quaterniond AlignmentForSmoother(const SmootherOptions& o, const Eigen::Quaterniond& q_WO);

// mimic_refine: the same residuals over every keyframe of a run.
struct RefineOptions {
  KeyframeSelectionOptions keyframes{0.0, 0.0, 0.0};  // every frame a keyframe
  SolverOptions solver{100, 30.0, 2, true};
  // Standard deviation of each point's isotropic prior around the filter's final estimate
  // [m]. The filter's final covariance already holds every observation the batch re-uses, so
  // as a prior it would count them twice and pin the map where the filter left it; the batch
  // keeps only this weak regularizer, which holds the depth of a point seen without
  // parallax. 0: the filter's final covariance after all.
  double point_prior_sigma_m = 1.0;
  // The map's cleaning (docs/refine.md, "Cleaning the map"): a point leaves the refined map
  // when its observing keyframes' rays span less than this (its depth is not observed;
  // SmootherGraph::PointParallax) [deg] ...
  double min_triangulation_angle_deg = 2.0;
  // ... when the RMS of its whitened reprojection residual components exceeds this: its
  // observations do not agree on one point (a track that slid, a moving or occluding-contour
  // feature) [σ_px] ...
  double max_reprojection_rms_sigma = 3.0;
  // ... or when the largest standard deviation of its marginal covariance after the solve
  // exceeds this: the window does not fix it (too little parallax for its depth, poses that
  // are themselves loose) [m].
  double max_point_sigma_m = 0.05;
};

// `node` is the `smoother:` section (absent keys take the defaults above); the noises come
// from `filter`. Throws core::Error naming the key.
SmootherOptions LoadSmootherOptions(const core::ConfigNode& node, const FilterOptions& filter);
// `o` with the residual noises (and the start prior's sigmas) taken from `filter`: the
// smoother's options when the config has no `smoother:` section.
SmootherOptions WithFilterNoise(SmootherOptions o, const FilterOptions& filter);
// `node` is the `refine:` section.
RefineOptions LoadRefineOptions(const core::ConfigNode& node);

}  // namespace mimic::backend::smoother
