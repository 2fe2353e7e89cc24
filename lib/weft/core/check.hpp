#pragma once
// Always-on checks for programming errors: they print both operands and never call exit.
#include <sstream>
#include <stdexcept>
#include <string>

namespace weft {

/// A broken internal invariant: a bug in weft, not bad input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
template <class A, class B>
[[noreturn]] void check_failed(const char* expr, const A& a, const B& b, const char* file, int line) {
  std::ostringstream s;
  s << file << ":" << line << ": check failed: " << expr << " (" << a << " vs " << b << ")";
  throw InternalError(s.str());
}
[[noreturn]] inline void check_failed(const char* expr, const char* file, int line) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) + ": check failed: " + expr);
}
}  // namespace detail

}  // namespace weft

#define WEFT_CHECK(cond)                                                  \
  do {                                                                    \
    if (!(cond)) ::weft::detail::check_failed(#cond, __FILE__, __LINE__); \
  } while (0)

#define WEFT_CHECK_OP(a, op, b)                                                                                       \
  do {                                                                                                                \
    const auto& weft_a_ = (a);                                                                                        \
    const auto& weft_b_ = (b);                                                                                        \
    if (!(weft_a_ op weft_b_)) ::weft::detail::check_failed(#a " " #op " " #b, weft_a_, weft_b_, __FILE__, __LINE__); \
  } while (0)
#define WEFT_CHECK_EQ(a, b) WEFT_CHECK_OP(a, ==, b)
#define WEFT_CHECK_LT(a, b) WEFT_CHECK_OP(a, <, b)
#define WEFT_CHECK_LE(a, b) WEFT_CHECK_OP(a, <=, b)
