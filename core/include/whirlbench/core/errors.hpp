// Errors raised for bad input: they name the parameter, its value and the valid range.
#pragma once

#include <stdexcept>
#include <string>

namespace whirlbench {

class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string parameter, double value, std::string valid_range);
  InvalidParameter(std::string parameter, std::string value, std::string valid_range);

  const std::string& parameter() const { return parameter_; }
  const std::string& value() const { return value_; }
  const std::string& valid_range() const { return valid_range_; }

 private:
  std::string parameter_;
  std::string value_;
  std::string valid_range_;
};

// Throws InvalidParameter unless lo <= value < hi (closed or open ends as flagged), value finite.
void require_in_range(const char* parameter, double value, double lo, double hi, bool lo_closed,
                      bool hi_closed);
void require_finite(const char* parameter, double value);
void require_positive(const char* parameter, double value);

}  // namespace whirlbench
