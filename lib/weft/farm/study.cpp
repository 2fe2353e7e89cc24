#include "weft/farm/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace weft::farm {
namespace {

std::string number(double x, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

}  // namespace

std::vector<StudyRun> study_ladder(double dt, double cg_tolerance, int levels, const std::string& integrator,
                                   bool has_reference) {
  const std::string prefix = integrator == "backward_euler" ? "be_" : "";
  std::vector<StudyRun> out;
  for (int j = 0; j < levels; ++j) {
    const double s = std::ldexp(1.0, -j);
    out.push_back(
        {prefix + (j == 0 ? "dt" : "dt_" + std::to_string(1 << j)), integrator, dt * s, cg_tolerance * s, false});
  }
  if (!has_reference) return out;
  const double s = std::ldexp(1.0, -(levels + 1));
  out.push_back(
      {prefix + "reference_dt_" + std::to_string(1 << (levels + 1)), integrator, dt * s, cg_tolerance * s, true});
  return out;
}

int predictable_horizon(const cache::CacheDiff& twin, double nudge) {
  for (size_t k = 0; k < twin.frames.size(); ++k)
    if (!(twin.frames[k].max_deviation <= kPredictableGrowth * nudge)) return twin.frames[k].frame - 1;
  return twin.frames.empty() ? std::numeric_limits<int>::max() : twin.frames.back().frame;
}

void add_errors(const cache::CacheDiff& d, StudyResult& r, int horizon) {
  double sum_squares = 0.0, diagonal_sum = 0.0;
  r.max_deviation = r.max_relative = r.max_deviation_predictable = r.max_relative_predictable = 0.0;
  for (const cache::FrameDiff& f : d.frames) {
    // NaN compares false: a run with non-finite positions gets an infinite error.
    r.max_deviation = f.non_finite > 0 ? INFINITY : std::max(r.max_deviation, f.max_deviation);
    r.max_relative = f.non_finite > 0 ? INFINITY : std::max(r.max_relative, f.max_relative);
    if (f.frame <= horizon) {
      r.max_deviation_predictable =
          f.non_finite > 0 ? INFINITY : std::max(r.max_deviation_predictable, f.max_deviation);
      r.max_relative_predictable = f.non_finite > 0 ? INFINITY : std::max(r.max_relative_predictable, f.max_relative);
    }
    sum_squares += f.rms_deviation * f.rms_deviation;
    diagonal_sum += f.diagonal;
  }
  const double n = std::max<double>(1.0, double(d.frames.size()));
  r.rms_deviation = std::sqrt(sum_squares / n);
  r.rms_relative = diagonal_sum > 0.0 ? r.rms_deviation / (diagonal_sum / n) : 0.0;
}

void mark_pareto(std::vector<StudyResult>& results) {
  for (StudyResult& a : results) {
    a.is_pareto = false;
    if (a.run.is_reference || a.run.nudge != 0.0 || a.exit_code != 0) continue;
    a.is_pareto = std::none_of(results.begin(), results.end(), [&](const StudyResult& b) {
      return &b != &a && !b.run.is_reference && b.run.nudge == 0.0 && b.exit_code == 0 &&
             b.wall_seconds <= a.wall_seconds && b.max_deviation <= a.max_deviation &&
             (b.wall_seconds < a.wall_seconds || b.max_deviation < a.max_deviation);
    });
  }
}

std::string study_csv(const std::vector<StudyResult>& results, int horizon) {
  std::ostringstream s;
  s << "name,integrator,dt_max_s,cg_tolerance,is_reference,exit_code,wall_seconds,substeps,max_deviation_m,"
       "rms_deviation_m,max_relative,rms_relative,max_penetrating_vertices,max_self_intersections,is_pareto,"
       "predictable_horizon_frame,max_deviation_predictable_m,max_relative_predictable\n";
  for (const StudyResult& r : results)
    s << r.run.name << "," << r.run.integrator << "," << number(r.run.dt_max, "%.9g") << ","
      << number(r.run.cg_tolerance, "%.9g") << "," << r.run.is_reference << "," << r.exit_code << ","
      << number(r.wall_seconds, "%.4f") << "," << r.substeps << "," << number(r.max_deviation, "%.6e") << ","
      << number(r.rms_deviation, "%.6e") << "," << number(r.max_relative, "%.6e") << ","
      << number(r.rms_relative, "%.6e") << "," << r.max_penetrating << "," << r.max_self_intersections << ","
      << r.is_pareto << "," << (horizon == std::numeric_limits<int>::max() ? -1 : horizon) << ","
      << number(r.max_deviation_predictable, "%.6e") << "," << number(r.max_relative_predictable, "%.6e") << "\n";
  return s.str();
}

}  // namespace weft::farm
