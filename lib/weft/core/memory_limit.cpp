#include "weft/core/memory_limit.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "weft/core/error.hpp"

namespace weft {

MemoryLimit memory_limit() {
  if (const char* text = std::getenv("WEFT_MAX_MEMORY")) {
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    double unit = 1.0;
    const std::string suffix = end == nullptr ? "" : end;
    if (suffix == "K") unit = 1024.0;
    if (suffix == "M") unit = 1024.0 * 1024.0;
    if (suffix == "G") unit = 1024.0 * 1024.0 * 1024.0;
    if (suffix == "T") unit = 1024.0 * 1024.0 * 1024.0 * 1024.0;
    const bool is_unit = suffix.empty() || unit > 1.0;
    if (end == text || !is_unit || !std::isfinite(value) || !(value > 0.0)) {
      throw InputError(std::string("WEFT_MAX_MEMORY: expected a number of bytes > 0, optionally with a K, M, G or T "
                                   "suffix (e.g. 8G), got '") +
                       text + "'");
    }
    return {value * unit, "WEFT_MAX_MEMORY"};
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  // Unknown (-1): no limit can be checked against; the run proceeds as it always did.
  if (pages <= 0 || page_size <= 0) return {std::numeric_limits<double>::infinity(), "unknown physical memory"};
  return {double(pages) * double(page_size), "the machine's physical memory"};
}

std::string format_bytes(double bytes) {
  static const char* const kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit + 1 < 7) {
    bytes /= 1024.0;
    ++unit;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, kUnits[unit]);
  return buffer;
}

}  // namespace weft
