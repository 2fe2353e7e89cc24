#!/usr/bin/env bash
# The module tests (tests/<module>, not the CLI tests of tests/app) built with AddressSanitizer and
# UndefinedBehaviorSanitizer in build-asan/; any report fails the run. Run after scripts/setup.sh. Warnings are not
# errors here: GCC 12 warns falsely inside <regex> under -fsanitize (the Release build of test.sh checks them).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWEFT_SANITIZE=ON -DWEFT_WERROR=OFF ${WEFT_CMAKE_ARGS:-} \
  >/dev/null
targets=()
for d in tests/*/; do
  m=$(basename "$d")
  if grep -qs "weft_test(" "$d/CMakeLists.txt"; then targets+=("test_$m"); fi
done
cmake --build build-asan -j"$(nproc)" --target weft "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
cd build-asan
ctest --output-on-failure -j"$(nproc)" --timeout 900 -L module
