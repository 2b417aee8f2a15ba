#include "whirlbench/core/errors.hpp"

#include <cmath>
#include <sstream>

#include "whirlbench/core/number_text.hpp"

namespace whirlbench {

std::string exact_number_text(double value) {
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

namespace {

std::string message(const std::string& parameter, const std::string& value,
                    const std::string& range) {
  return "parameter '" + parameter + "' = " + value + " is invalid: valid range " + range;
}

std::string range_text(double lo, double hi, bool lo_closed, bool hi_closed) {
  auto bound = [](double b) {
    if (std::isinf(b)) return std::string(b > 0 ? "inf" : "-inf");
    return exact_number_text(b);
  };
  return std::string(lo_closed ? "[" : "(") + bound(lo) + ", " + bound(hi) +
         (hi_closed ? "]" : ")");
}

}  // namespace

InvalidParameter::InvalidParameter(std::string parameter, double value, std::string valid_range)
    : InvalidParameter(std::move(parameter), exact_number_text(value), std::move(valid_range)) {}

InvalidParameter::InvalidParameter(std::string parameter, std::string value,
                                   std::string valid_range)
    : std::invalid_argument(message(parameter, value, valid_range)),
      parameter_(std::move(parameter)),
      value_(std::move(value)),
      valid_range_(std::move(valid_range)) {}

void require_finite(const char* parameter, double value) {
  if (!std::isfinite(value)) throw InvalidParameter(parameter, value, "a finite number");
}

void require_positive(const char* parameter, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw InvalidParameter(parameter, value, "(0, inf), finite");
  }
}

void require_in_range(const char* parameter, double value, double lo, double hi, bool lo_closed,
                      bool hi_closed) {
  const bool above = lo_closed ? value >= lo : value > lo;
  const bool below = hi_closed ? value <= hi : value < hi;
  if (!std::isfinite(value) || !above || !below) {
    throw InvalidParameter(parameter, value, range_text(lo, hi, lo_closed, hi_closed));
  }
}

}  // namespace whirlbench
