#pragma once
// `weft study --prepare`: the study folder's run scenes and its manifest DIR/study.json.
#include <optional>
#include <string>
#include <vector>

#include "weft/cache/frame_range.hpp"
#include "weft/farm/study.hpp"

namespace weft::farm {

/// What a study measures and where it goes.
struct StudyRequest {
  std::string scene;                        ///< the scene file, as given
  std::string dir;                          ///< the study folder
  int levels = 3;                           ///< rungs of each ladder before the reference
  std::optional<cache::FrameRange> frames;  ///< frames the errors are measured over; empty: all
};

/// Writes DIR/runs/<name>.json for each run of the scene's ladder and DIR/study.json; returns the ladder:
/// backward Euler's rungs, the nudged twin of the coarsest default rung, the default rungs and the reference last.
std::vector<StudyRun> prepare_study(const StudyRequest& request);

}  // namespace weft::farm
