// `weft diff A B`: per-frame vertex deviation of cache B from cache A (lib/weft/cache/cache_diff.hpp), as a table.
#include <cmath>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "errors.hpp"
#include "incomplete_note.hpp"
#include "parse_frame_range.hpp"
#include "weft/cache/cache_diff.hpp"
#include "weft/core/error.hpp"

namespace weft::app {
namespace {

// A tolerance must be a finite number >= 0 (NaN would make every comparison pass or fail silently).
void check_tolerance(const char* option, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    throw InputError(std::string(option) + ": expected a finite number >= 0, got " + text);
  }
}

// "sheet:2047" for the vertex of a row's largest deviation, "-" when there is none.
std::string where(const cache::CacheDiff& report, const cache::FrameDiff& row) {
  if (row.max_cloth < 0) return "-";
  return report.cloths[static_cast<std::size_t>(row.max_cloth)] + ":" + std::to_string(row.max_vertex);
}

std::string verdict(const cache::FrameDiff& row) {
  if (row.non_finite > 0) return "over (" + std::to_string(row.non_finite) + " non-finite)";
  return row.is_within ? "ok" : "over";
}

void print_row(const cache::CacheDiff& report, const cache::FrameDiff& row) {
  std::printf("%8d %10.3e %10.3e %10.3e %10.3e %10.3e %11.3e  %-7s %s\n", row.frame, row.max_deviation,
              row.rms_deviation, row.max_relative, row.rms_relative, row.diagonal, row.allowed, verdict(row).c_str(),
              where(report, row).c_str());
}

}  // namespace

int diff_command(const DiffArgs& args) {
  return guarded("", [&] {
    check_tolerance("--tol-abs", args.tol_abs);
    check_tolerance("--tol-rel", args.tol_rel);
    cache::DiffOptions options;
    options.tol_abs = args.tol_abs;
    options.tol_rel = args.tol_rel;
    if (!args.frames.empty()) options.frames = parse_frame_range(args.frames);
    const cache::CacheDiff report = cache::diff_caches(args.a, args.b, options);

    std::printf("a: %s\nb: %s\n", report.path_a.c_str(), report.path_b.c_str());
    note_incomplete(report.path_a, report.incomplete_rows_a);
    note_incomplete(report.path_b, report.incomplete_rows_b);
    std::printf("cloths: %zu (%d vertices), frames: %zu; a frame is over tolerance when max > %g m + %g x diag\n",
                report.cloths.size(), report.vertex_count, report.frames.size(), args.tol_abs, args.tol_rel);
    std::printf("%8s %10s %10s %10s %10s %10s %11s  %-7s %s\n", "frame", "max (m)", "rms (m)", "max/diag", "rms/diag",
                "diag (m)", "allowed (m)", "verdict", "at (cloth:vertex)");
    for (const cache::FrameDiff& row : report.frames) print_row(report, row);

    if (report.first_over >= 0) {
      const cache::FrameDiff& first = report.frames[static_cast<std::size_t>(report.first_over)];
      if (first.non_finite > 0) {
        std::printf("first frame over tolerance: %d (non-finite vertices: %d, the first at %s)\n", first.frame,
                    first.non_finite, where(report, first).c_str());
      } else {
        std::printf("first frame over tolerance: %d (max %.3e m > allowed %.3e m, at %s)\n", first.frame,
                    first.max_deviation, first.allowed, where(report, first).c_str());
      }
    } else {
      std::printf("all %zu frames within tolerance\n", report.frames.size());
    }
    std::printf("summary: %d of %zu frames over tolerance", report.over_count, report.frames.size());
    if (report.worst >= 0) {
      const cache::FrameDiff& worst = report.frames[static_cast<std::size_t>(report.worst)];
      if (worst.non_finite > 0) {
        std::printf("; non-finite positions from frame %d, %s", worst.frame, where(report, worst).c_str());
      } else if (worst.max_deviation == 0.0) {
        std::printf("; no vertex moved");
      } else {
        std::printf("; largest max %.3e m (%.3e of the diagonal) at frame %d, %s", worst.max_deviation,
                    worst.max_relative, worst.frame, where(report, worst).c_str());
      }
    }
    std::printf("\n");
    return report.is_within() ? int(ExitCode::kOk) : int(ExitCode::kSimulationFailed);
  });
}

}  // namespace weft::app
