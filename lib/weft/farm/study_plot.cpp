#include "weft/farm/study_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace weft::farm {
namespace {

std::string number(double x, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

}  // namespace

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

}  // namespace weft::farm
