#pragma once
// The study's log-log plot of error against run time, with the Pareto front and the chaos floor.
#include <limits>
#include <string>
#include <vector>

#include "weft/farm/study.hpp"

namespace weft::farm {

/// A log-log SVG of max relative deviation against wall time: one labelled point per run, the front joined.
/// `floor` (a fraction of the diagonal, or <= 0 for none) is drawn as a dashed line: the chaos floor. With a
/// `horizon` frame before the shot's end, each run's error up to it is drawn too, hollow and joined dashed.
std::string study_svg(const std::vector<StudyResult>& results, const std::string& title, double floor = 0.0,
                      int horizon = std::numeric_limits<int>::max());

}  // namespace weft::farm
