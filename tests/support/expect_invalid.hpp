#pragma once

/// @file
/// GoogleTest helpers for the "bad input" tier of errors: a call must throw (usually
/// std::invalid_argument) and its message must contain a given text, e.g. the function name and
/// the bad value ("graspkit::fn: mu must be >= 0, got -1").
///
///   graspkit::test::expect_invalid([&] { (void)graspkit::f(bad); }, "graspkit::f: mu");
///   EXPECT_THAT(graspkit::test::invalid_argument_message([&] { ... }), HasSubstr("..."));
///
/// The first form records a non-fatal failure (naming the expected text) when nothing or another
/// exception type is thrown; the second returns the message, so that gtest reports the caller's
/// line on a mismatch.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace graspkit {
namespace test {

/// Calls f(), expects an exception of type E whose what() contains `text`.
template <typename E, typename F>
void expect_throw_with(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception thrown, expected one with: " << text;
  } catch (const E& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(text));
  } catch (...) {
    ADD_FAILURE() << "wrong exception type, expected one with: " << text;
  }
}

/// Calls f(), expects std::invalid_argument whose what() contains `text`.
template <typename F>
void expect_invalid(F&& f, const std::string& text) {
  expect_throw_with<std::invalid_argument>(std::forward<F>(f), text);
}

/// Calls f() and returns the what() of the std::invalid_argument it throws, or
/// "<no std::invalid_argument thrown>" when it returns normally (other exceptions propagate).
template <typename F>
[[nodiscard]] std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

}  // namespace test
}  // namespace graspkit
