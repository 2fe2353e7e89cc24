// `weft ccd FILE...`: the conservative CCD (lib/weft/collision) against benchmark queries with exact ground truth.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/collision/ccd.hpp"
#include "weft/collision/ccd_queries.hpp"
#include "weft/core/error.hpp"

namespace weft::app {
namespace {

struct Tally {
  long queries = 0;
  long colliding = 0;
  long missed = 0;
  long false_alarms = 0;
  double seconds = 0.0;

  void add(const Tally& o) {
    queries += o.queries;
    colliding += o.colliding;
    missed += o.missed;
    false_alarms += o.false_alarms;
    seconds += o.seconds;
  }
};

collision::QueryKind kind_of(const std::string& path, const std::string& forced) {
  if (forced == "vf") return collision::QueryKind::kVertexFace;
  if (forced == "ee") return collision::QueryKind::kEdgeEdge;
  if (const auto kind = collision::kind_from_path(path)) return *kind;
  throw InputError(path +
                   ": cannot tell vertex-face from edge-edge queries (no vertex-face/ or edge-edge/ folder, no "
                   "vf/ee at the end of the name); pass --kind vf or --kind ee");
}

// Runs every query of `file`, printing each missed one to stderr.
Tally run_queries(const collision::QueryFile& file, double min_distance, const collision::CcdSettings& settings) {
  Tally tally;
  std::vector<char> reported(file.queries.size());
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t q = 0; q < file.queries.size(); ++q) {
    const collision::CcdQuery& query = file.queries[q];
    double toi = 0.0;
    reported[q] = file.kind == collision::QueryKind::kVertexFace
                      ? collision::vertex_face_ccd(query.t0, query.t1, min_distance, &toi, settings)
                      : collision::edge_edge_ccd(query.t0, query.t1, min_distance, &toi, settings);
  }
  tally.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t q = 0; q < file.queries.size(); ++q) {
    const bool is_colliding = file.queries[q].is_colliding;
    ++tally.queries;
    tally.colliding += is_colliding;
    if (is_colliding && !reported[q]) {
      ++tally.missed;
      std::fprintf(stderr, "weft: missed: %s: query %zu (rows %zu-%zu)\n", file.path.c_str(), q, 8 * q + 1, 8 * q + 8);
    }
    tally.false_alarms += !is_colliding && reported[q];
  }
  return tally;
}

void print_row(int width, const std::string& name, const char* kind, const Tally& t) {
  const double us = t.queries > 0 ? 1e6 * t.seconds / double(t.queries) : 0.0;
  std::printf("%-*s  %-4s %8ld %6ld %7ld %13ld %10.2f\n", width, name.c_str(), kind, t.queries, t.colliding, t.missed,
              t.false_alarms, us);
}

}  // namespace

int ccd_command(const CcdArgs& args) {
  return guarded("", [&] {
    if (!args.truth.empty() && args.files.size() != 1)
      throw InputError("--truth: names the truth of one query file, but " + std::to_string(args.files.size()) +
                       " were given");
    std::vector<collision::QueryFile> files;
    for (const std::string& path : args.files) {
      // An unreadable file is an I/O error (exit 3) before its name is asked for a kind.
      if (!std::ifstream(path)) throw IoError(path + ": cannot open file");
      files.push_back(collision::read_query_file(path, kind_of(path, args.kind), args.truth));
    }

    int width = 5;
    for (const collision::QueryFile& f : files) width = std::max(width, int(f.path.size()));
    std::printf("%-*s  %-4s %8s %6s %7s %13s %10s\n", width, "file", "kind", "queries", "true", "missed",
                "false alarms", "us/query");
    collision::CcdSettings settings;
    settings.tolerance = args.tolerance;
    Tally total;
    for (const collision::QueryFile& f : files) {
      const Tally t = run_queries(f, args.min_distance, settings);
      print_row(width, f.path, f.kind == collision::QueryKind::kVertexFace ? "vf" : "ee", t);
      total.add(t);
    }
    print_row(width, "total", "", total);
    if (total.missed > 0) {
      std::fprintf(stderr, "weft: error: %ld of %ld collisions missed\n", total.missed, total.colliding);
      return int(ExitCode::kSimulationFailed);
    }
    return int(ExitCode::kOk);
  });
}

}  // namespace weft::app
