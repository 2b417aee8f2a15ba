// The suites' one comparison of computed numbers (in the spirit of MuJoCo's test tolerances):
// EXPECT_CLOSE(actual, expected, tolerance) passes where |actual - expected| <= absolute +
// relative |expected|, for one number, for the components of a state (x, y, vx, vy or rho,
// theta, rho_dot, theta_dot) and element by element for arrays and vectors. On failure it prints
// each value (17 digits), the difference and the tolerance it was held to, per component, so a
// failing comparison says by how much it missed. A plain number as the tolerance is absolute, as
// in EXPECT_NEAR; test::relative(r) and Tolerance{absolute, relative} give the others. The
// caller states where each tolerance comes from, beside it.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace whirlbench::test {

// |actual - expected| <= absolute + relative |expected| (each component's own |expected|).
struct Tolerance {
  double absolute = 0.0;                                                   // in the values' units
  double relative = 0.0;                                                   // of |expected|
  constexpr Tolerance(double absolute_value, double relative_value = 0.0)  // NOLINT: implicit
      : absolute(absolute_value), relative(relative_value) {}
  double bound(double expected) const { return absolute + relative * std::abs(expected); }
};

// A purely relative tolerance, of |expected|.
constexpr Tolerance relative(double r) {
  return Tolerance(0.0, r);
}

namespace near_detail {

struct Component {
  std::string name;  // "" for a single number
  double actual = 0.0, expected = 0.0;
};

inline std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// "[k]", appended rather than "[" + s: GCC 12 warns (-Wrestrict) on that form.
inline std::string index_name(std::size_t k) {
  std::string s = "[";
  s.append(std::to_string(k)).append("]");
  return s;
}

inline std::string short_number(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

// Equal values (infinities of one sign included) pass; a NaN on either side fails.
inline bool within(const Component& c, const Tolerance& tol) {
  if (c.actual == c.expected) return true;
  return std::abs(c.actual - c.expected) <= tol.bound(c.expected);
}

inline std::string describe(const Tolerance& tol) {
  std::string s = short_number(tol.absolute);
  if (tol.relative != 0.0) s += " + " + short_number(tol.relative) + " |expected|";
  return s;
}

inline ::testing::AssertionResult compare(const char* actual_text, const char* expected_text,
                                          const char* tolerance_text,
                                          const std::vector<Component>& cs, const Tolerance& tol) {
  std::size_t failed = 0;
  for (const Component& c : cs) failed += within(c, tol) ? 0 : 1;
  if (failed == 0) return ::testing::AssertionSuccess();
  ::testing::AssertionResult r = ::testing::AssertionFailure();
  r << actual_text << " is not close to " << expected_text << " within " << tolerance_text << " ("
    << describe(tol) << ")";
  if (cs.size() > 1) r << " in " << failed << " of " << cs.size() << " components";
  r << ":";
  for (const Component& c : cs) {
    if (within(c, tol)) continue;
    r << "\n  " << (c.name.empty() ? std::string() : c.name + ": ") << "actual " << number(c.actual)
      << ", expected " << number(c.expected) << ", difference "
      << short_number(c.actual - c.expected) << ", tolerance "
      << short_number(tol.bound(c.expected));
  }
  return r;
}

template <class T>
concept CartesianState = requires(const T& s) {
  { s.x } -> std::convertible_to<double>;
  { s.y } -> std::convertible_to<double>;
  { s.vx } -> std::convertible_to<double>;
  { s.vy } -> std::convertible_to<double>;
};

template <class T>
concept PolarState = requires(const T& s) {
  { s.rho } -> std::convertible_to<double>;
  { s.theta } -> std::convertible_to<double>;
  { s.rho_dot } -> std::convertible_to<double>;
  { s.theta_dot } -> std::convertible_to<double>;
};

template <CartesianState T>
std::array<double, 4> values(const T& s) {
  return {s.x, s.y, s.vx, s.vy};
}
template <PolarState T>
std::array<double, 4> values(const T& s) {
  return {s.rho, s.theta, s.rho_dot, s.theta_dot};
}
template <std::size_t N>
std::array<double, N> values(const std::array<double, N>& a) {
  return a;
}

template <class T>
constexpr const char* component_name(std::size_t k) {
  if constexpr (CartesianState<T>) {
    constexpr const char* names[] = {"x", "y", "vx", "vy"};
    return names[k];
  } else if constexpr (PolarState<T>) {
    constexpr const char* names[] = {"rho", "theta", "rho_dot", "theta_dot"};
    return names[k];
  } else {
    return "";
  }
}

template <class A, class E>
std::vector<Component> pair_up(const A& actual, const E& expected) {
  const auto a = values(actual);
  const auto e = values(expected);
  static_assert(a.size() == e.size(), "EXPECT_CLOSE: the two sides have different sizes");
  std::vector<Component> cs;
  for (std::size_t k = 0; k < a.size(); ++k) {
    std::string name = component_name<A>(k);
    if (name.empty()) name = component_name<E>(k);
    if (name.empty()) name = near_detail::index_name(k);
    cs.push_back({name, a[k], e[k]});
  }
  return cs;
}

template <class T>
concept Componentwise = requires(const T& t) {
  values(t);
};

}  // namespace near_detail

// One number.
inline ::testing::AssertionResult close_format(const char* actual_text, const char* expected_text,
                                               const char* tolerance_text, double actual,
                                               double expected, const Tolerance& tol) {
  return near_detail::compare(actual_text, expected_text, tolerance_text, {{"", actual, expected}},
                              tol);
}

// Two states or fixed-size arrays, component by component (a state against an array of its
// components in the order x, y, vx, vy or rho, theta, rho_dot, theta_dot).
template <near_detail::Componentwise A, near_detail::Componentwise E>
::testing::AssertionResult close_format(const char* actual_text, const char* expected_text,
                                        const char* tolerance_text, const A& actual,
                                        const E& expected, const Tolerance& tol) {
  return near_detail::compare(actual_text, expected_text, tolerance_text,
                              near_detail::pair_up(actual, expected), tol);
}

// Two vectors, element by element; vectors of different lengths fail, naming both lengths.
inline ::testing::AssertionResult close_format(const char* actual_text, const char* expected_text,
                                               const char* tolerance_text,
                                               const std::vector<double>& actual,
                                               const std::vector<double>& expected,
                                               const Tolerance& tol) {
  if (actual.size() != expected.size()) {
    return ::testing::AssertionFailure() << actual_text << " has " << actual.size() << " elements, "
                                         << expected_text << " has " << expected.size();
  }
  std::vector<near_detail::Component> cs;
  for (std::size_t k = 0; k < actual.size(); ++k) {
    cs.push_back({near_detail::index_name(k), actual[k], expected[k]});
  }
  return near_detail::compare(actual_text, expected_text, tolerance_text, cs, tol);
}

}  // namespace whirlbench::test

#define EXPECT_CLOSE(actual, expected, tolerance) \
  EXPECT_PRED_FORMAT3(::whirlbench::test::close_format, actual, expected, tolerance)
#define ASSERT_CLOSE(actual, expected, tolerance) \
  ASSERT_PRED_FORMAT3(::whirlbench::test::close_format, actual, expected, tolerance)
