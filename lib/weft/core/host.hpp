#pragma once
// Who and when, as the farm's statuses and the output-folder lock record them.
#include <string>

namespace weft {

/// this machine's host name ("localhost" when it cannot be read)
std::string host_name();

/// the current time in UTC, ISO 8601 to the second: "2026-12-22T03:04:05Z"
std::string utc_now();

}  // namespace weft
