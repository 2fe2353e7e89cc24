// Byte counts as messages show them, and the memory limit read from WEFT_MAX_MEMORY.
#include "weft/core/memory_limit.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "weft/core/error.hpp"

namespace weft {
namespace {

TEST(MemoryLimit, FormatsBytesInBinaryUnitsWithThreeDigits) {
  EXPECT_EQ(format_bytes(0), "0 bytes");
  EXPECT_EQ(format_bytes(1023), "1023 bytes");
  EXPECT_EQ(format_bytes(1024), "1 KiB");
  EXPECT_EQ(format_bytes(double(256u << 20)), "256 MiB");
  EXPECT_EQ(format_bytes(1.5 * 1024 * 1024 * 1024), "1.5 GiB");
  EXPECT_EQ(format_bytes(12.34 * 1024 * 1024), "12.3 MiB");
}

TEST(MemoryLimit, ReadsWeftMaxMemoryWithItsSuffix) {
  ::setenv("WEFT_MAX_MEMORY", "3G", 1);
  const MemoryLimit limit = memory_limit();
  EXPECT_EQ(limit.bytes, 3.0 * 1024 * 1024 * 1024);  // a power-of-two multiple: exact
  EXPECT_EQ(limit.source, "WEFT_MAX_MEMORY");
  ::setenv("WEFT_MAX_MEMORY", "3GB", 1);
  EXPECT_THROW(memory_limit(), InputError);
  ::unsetenv("WEFT_MAX_MEMORY");
}

}  // namespace
}  // namespace weft
