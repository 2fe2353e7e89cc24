#pragma once
// The memory a process may take, and byte counts as people read them.
#include <string>

namespace weft {

/// The memory a run may take, bytes, and where that figure comes from.
struct MemoryLimit {
  double bytes = 0.0;
  std::string source;  ///< "the machine's physical memory" or "WEFT_MAX_MEMORY"
};
/// WEFT_MAX_MEMORY when set (bytes, or with a K, M, G or T suffix in powers of 1024; InputError if it is not such a
/// number), else the machine's physical memory (sysconf(_SC_PHYS_PAGES) * page size).
MemoryLimit memory_limit();

/// "1.5 GiB" (binary units, 3 digits).
std::string format_bytes(double bytes);

}  // namespace weft
