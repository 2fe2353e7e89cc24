#pragma once
// The job description of each kind of WORK, as `weft farm submit` writes it to DIR/farm.json.
#include <nlohmann/json.hpp>
#include <string>

#include "weft/farm/job.hpp"
#include "weft/farm/suite.hpp"
#include "weft/farm/wedge.hpp"

namespace weft::farm {

/// Where a job's tasks come from and where it goes: `weft` the binary, `dir` the farm folder (both absolute).
struct JobPlace {
  std::string weft;
  std::string dir;
  std::string work;  ///< the WORK file, absolute
};

/// One task per variant: `weft run VARIANT.json -o DIR/runs/<name> --resume`.
Job wedge_job(const WedgeManifest& wedge, const JobPlace& place);

/// One task per run of a study manifest (`weft study --prepare`, its study.json `j`): `weft run` of the run's
/// scene into the run's folder, with --resume; collect also writes the study's table, CSV and plot.
Job study_job(const nlohmann::json& j, const JobPlace& place);

/// One task per suite scene: `weft run SCENE -o DIR/runs/<name> --resume [--frames A:B]`, then `weft diff GOLDEN
/// DIR/runs/<name>/cache.h5` with the entry's tolerances (and frames).
Job suite_job(const Suite& suite, const JobPlace& place);

/// K chunk tasks chunk_1..chunk_K of frames first..last, each `weft run SCENE -o DIR/shot --resume --frames A:B`
/// after the previous one.
Job shot_job(const std::string& scene, int first, int last, int chunks, const JobPlace& place);

/// "%.17g": a number as text that reads back as the same double.
std::string exact_number(double x);

}  // namespace weft::farm
