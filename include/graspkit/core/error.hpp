#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Core>

/// @file
/// Error helpers shared by all graspkit headers.
///
/// Three tiers (see docs/conventions.md): bad user input throws `std::invalid_argument` whose
/// message names the function and the offending value; expected outcomes (not force closure,
/// degenerate hull, no antipodal pair) are returned as values; internal invariants abort.

namespace graspkit {
namespace detail {

/// Concatenates its arguments with `operator<<` into a string.
template <typename... Args>
[[nodiscard]] std::string cat(Args&&... args) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << std::forward<Args>(args));
  return os.str();
}

/// Cold, non-inlined throw of `std::invalid_argument("<function>: <message>")`.
[[noreturn]] __attribute__((noinline, cold)) inline void throw_invalid_argument(
    const char* function, const std::string& message) {
  throw std::invalid_argument(std::string(function) + ": " + message);
}

/// Throws `std::invalid_argument` built from `function` and the streamed `args` unless `cond`.
template <typename... Args>
inline void require(bool cond, const char* function, Args&&... args) {
  if (__builtin_expect(!cond, 0)) throw_invalid_argument(function, cat(std::forward<Args>(args)...));
}

/// Aborts with a message: an internal invariant of graspkit was violated (a bug, not bad input).
[[noreturn]] __attribute__((noinline, cold)) inline void internal_error(const char* what) {
  std::fprintf(stderr, "graspkit internal error: %s\n", what);
  std::abort();
}

/// Always-on cheap internal check (kept in Release builds).
#define GRASPKIT_DEMAND(cond)                                                      \
  do {                                                                             \
    if (__builtin_expect(!(cond), 0)) ::graspkit::detail::internal_error(#cond);   \
  } while (0)

/// Throws `std::invalid_argument` unless every coefficient of `m` is finite; names the first bad
/// entry as `(row, col) = value`.
template <typename Derived>
inline void require_finite(const Derived& m, const char* function, const char* name) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const auto v = m(i, j);
      if (!std::isfinite(static_cast<double>(v))) {
        throw_invalid_argument(function, cat(name, " has a non-finite entry at (", i, ", ", j,
                                             ") = ", static_cast<double>(v)));
      }
    }
  }
}

}  // namespace detail
}  // namespace graspkit
