#include "tools/common/smoother_csv.h"

#include <fstream>

#include "core/text_table.h"
#include "core/number_format.h"

namespace mimic::tools {
namespace {

void WriteTest(std::ostream& out, const backend::smoother::PooledTest& t) {
  out << ',' << core::FormatExact(t.statistic) << ',' << t.dof << ','
      << core::FormatExact(t.doubtful_bound) << ',' << core::FormatExact(t.inconsistent_bound);
}

}  // namespace

void WriteConsistencyCsv(const std::string& path,
                         const std::vector<backend::smoother::ConsistencyReport>& reports) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "frame,t_ns,level,reason,pose_nees,feature_nees,features";
  for (const char* test : {"nees", "nis_image", "nis_orientation", "nis_inertial", "calibration"}) {
    out << ',' << test << ',' << test << "_dof," << test << "_doubtful_bound," << test
        << "_inconsistent_bound";
  }
  out << ",focal_scale,focal_scale_sigma,reprojection_chi2_per_residual"
         ",orientation_chi2_per_residual,accel_chi2_per_residual,gyro_chi2_per_residual\n";
  for (const auto& r : reports) {
    out << r.frame << ',' << r.t_ns << ',' << backend::smoother::ToString(r.level) << ','
        << (r.reason.empty() ? "-" : r.reason) << ',' << core::FormatExact(r.pose_nees) << ','
        << core::FormatExact(r.feature_nees) << ',' << r.features;
    WriteTest(out, r.nees);
    WriteTest(out, r.nis_image);
    WriteTest(out, r.nis_orientation);
    WriteTest(out, r.nis_inertial);
    WriteTest(out, r.calibration);
    out << ',' << core::FormatExact(r.focal_scale) << ',' << core::FormatExact(r.focal_scale_sigma)
        << ',' << core::FormatExact(r.reprojection_chi2_per_residual) << ','
        << core::FormatExact(r.orientation_chi2_per_residual) << ','
        << core::FormatExact(r.accel_chi2_per_residual) << ','
        << core::FormatExact(r.gyro_chi2_per_residual) << '\n';
  }
  writer.Commit();
}

void WriteSmootherCsv(const std::string& path,
                      const std::vector<backend::smoother::SmootherUpdate>& updates) {
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "frame,t_ns,solve_ms,iterations,final_cost,converged,queued,covariance_ms\n";
  for (const auto& u : updates) {
    out << u.frame << ',' << u.t_ns << ',' << core::FormatExact(u.solve.solve_ms) << ','
        << u.solve.iterations << ',' << core::FormatExact(u.solve.final_cost) << ','
        << (u.solve.converged ? 1 : 0) << ',' << u.queued << ','
        << core::FormatExact(u.solve.covariance_ms) << '\n';
  }
  writer.Commit();
}

}  // namespace mimic::tools
