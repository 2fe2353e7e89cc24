#pragma once
#include <chrono>
#include <cstdio>
namespace weft {
struct ProbeSum {
  const char* name; double s = 0; long n = 0;
  explicit ProbeSum(const char* nm) : name(nm) {}
  ~ProbeSum() { std::fprintf(stderr, "PROBE %-24s %9.3f s %9ld\n", name, s, n); }
};
struct ProbeScope {
  ProbeSum& p; std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  explicit ProbeScope(ProbeSum& q) : p(q) {}
  ~ProbeScope() { p.s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); ++p.n; }
};
}
#define PROBE(nm) static ::weft::ProbeSum probe_sum_##nm(#nm); ::weft::ProbeScope probe_scope_##nm(probe_sum_##nm)
