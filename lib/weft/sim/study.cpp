#include "weft/sim/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace weft::sim {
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

std::string study_svg(const std::vector<StudyResult>& results, const std::string& title, double floor, int horizon) {
  const bool has_window = horizon != std::numeric_limits<int>::max();
  // Plot area and decade ranges that hold every finished, non-reference run with a positive error.
  const double width = 640, height = 440, left = 80, right = 150, top = 40, bottom = 60;
  std::vector<const StudyResult*> points;
  for (const StudyResult& r : results)
    if (!r.run.is_reference && r.run.nudge == 0.0 && r.wall_seconds > 0.0 && r.max_relative > 0.0 &&
        std::isfinite(r.max_relative))
      points.push_back(&r);
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const StudyResult* r : points) {
    x_lo = std::min(x_lo, std::log10(r->wall_seconds)), x_hi = std::max(x_hi, std::log10(r->wall_seconds));
    y_lo = std::min(y_lo, std::log10(100.0 * r->max_relative)),
    y_hi = std::max(y_hi, std::log10(100.0 * r->max_relative));
    if (has_window && r->max_relative_predictable > 0.0 && std::isfinite(r->max_relative_predictable))
      y_lo = std::min(y_lo, std::log10(100.0 * r->max_relative_predictable));
  }
  if (points.empty()) x_lo = y_lo = 0.0, x_hi = y_hi = 1.0;
  if (floor > 0.0) y_lo = std::min(y_lo, std::log10(100.0 * floor)), y_hi = std::max(y_hi, std::log10(100.0 * floor));
  x_lo = std::floor(x_lo), x_hi = std::max(std::ceil(x_hi), x_lo + 1);
  y_lo = std::floor(y_lo), y_hi = std::max(std::ceil(y_hi), y_lo + 1);
  const auto px = [&](double seconds) {
    return left + (std::log10(seconds) - x_lo) / (x_hi - x_lo) * (width - left - right);
  };
  const auto py = [&](double percent) {
    return height - bottom - (std::log10(percent) - y_lo) / (y_hi - y_lo) * (height - top - bottom);
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << left << "\" y=\"24\" font-size=\"14\">" << title << "</text>\n";
  // Decade grid lines and labels.
  for (double e = x_lo; e <= x_hi + 1e-9; ++e) {
    const double x = px(std::pow(10.0, e));
    s << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << height - bottom
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << x << "\" y=\"" << height - bottom + 18 << "\" text-anchor=\"middle\">"
      << number(std::pow(10.0, e), "%g") << "</text>\n";
  }
  for (double e = y_lo; e <= y_hi + 1e-9; ++e) {
    const double y = py(std::pow(10.0, e));
    s << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << width - right << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << number(std::pow(10.0, e), "%g") << "%</text>\n";
  }
  s << "<text x=\"" << (left + width - right) / 2 << "\" y=\"" << height - 18
    << "\" text-anchor=\"middle\">wall time, s (log)</text>\n<text x=\"18\" y=\"" << (top + height - bottom) / 2
    << "\" transform=\"rotate(-90 18 " << (top + height - bottom) / 2
    << ")\" text-anchor=\"middle\">max deviation from reference, % of box diagonal (log)</text>\n";
  // The Pareto front, joined in order of time, then every point.
  std::vector<const StudyResult*> front;
  for (const StudyResult* r : points)
    if (r->is_pareto) front.push_back(r);
  std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->wall_seconds < b->wall_seconds; });
  if (front.size() > 1) {
    s << "<polyline fill=\"none\" stroke=\"#c33\" stroke-width=\"2\" points=\"";
    for (const StudyResult* r : front) s << px(r->wall_seconds) << "," << py(100.0 * r->max_relative) << " ";
    s << "\"/>\n";
  }
  // The predictable window's errors: what the settings themselves cost. Labelled there when drawn, since the
  // whole-shot points then crowd at the chaos floor.
  std::vector<const StudyResult*> window;
  for (const StudyResult* r : points)
    if (has_window && r->max_relative_predictable > 0.0 && std::isfinite(r->max_relative_predictable))
      window.push_back(r);
  for (const StudyResult* r : points) {
    const double x = px(r->wall_seconds), y = py(100.0 * r->max_relative);
    s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << (r->is_pareto ? "#c33" : "#36c")
      << "\"/>\n";
    if (window.empty()) s << "<text x=\"" << x + 8 << "\" y=\"" << y - 6 << "\">" << r->run.name << "</text>\n";
  }
  // Each integrator's rungs joined in order of time.
  std::sort(window.begin(), window.end(), [](auto* a, auto* b) {
    return std::make_pair(a->run.integrator, a->wall_seconds) < std::make_pair(b->run.integrator, b->wall_seconds);
  });
  for (size_t k = 0; k < window.size();) {
    size_t end = k;
    while (end < window.size() && window[end]->run.integrator == window[k]->run.integrator) ++end;
    s << "<polyline fill=\"none\" stroke=\"#36c\" stroke-dasharray=\"4 3\" points=\"";
    for (size_t j = k; j < end; ++j)
      s << px(window[j]->wall_seconds) << "," << py(100.0 * window[j]->max_relative_predictable) << " ";
    s << "\"/>\n";
    k = end;
  }
  for (const StudyResult* r : window) {
    const double x = px(r->wall_seconds), y = py(100.0 * r->max_relative_predictable);
    s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"white\" stroke=\"#36c\" stroke-width=\"2\"/>\n"
      << "<text x=\"" << x + 8 << "\" y=\"" << y - 6 << "\">" << r->run.name << "</text>\n";
  }
  if (!window.empty())
    s << "<text x=\"" << width - right + 10 << "\" y=\"" << top + 28 << "\" fill=\"#36c\">hollow: frames to " << horizon
      << "</text>\n<text x=\"" << width - right + 10 << "\" y=\"" << top + 44
      << "\" fill=\"#36c\">(before chaos)</text>\n";
  if (floor > 0.0) {
    const double y = py(100.0 * floor);
    s << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << width - right << "\" y2=\"" << y
      << "\" stroke=\"#888\" stroke-dasharray=\"6 4\"/>\n<text x=\"" << width - right + 10 << "\" y=\"" << y + 4
      << "\" fill=\"#666\">chaos floor</text>\n";
  }
  s << "<text x=\"" << width - right + 10 << "\" y=\"" << top + 10
    << "\" fill=\"#c33\">red: Pareto front</text>\n</svg>\n";
  return s.str();
}

}  // namespace weft::sim
