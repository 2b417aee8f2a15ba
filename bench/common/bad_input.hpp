// Bad input met by the command line that is not a single out-of-range parameter: an unreadable or
// malformed file, a bad batch line, a bad --grid specification. The executable reports it on one
// line of stderr and exits with status 2, like whirlbench::InvalidParameter.
#pragma once

#include <stdexcept>
#include <string>

namespace whirlbench::cli {

class BadInput : public std::runtime_error {
 public:
  explicit BadInput(const std::string& message);
};

// Collapses a possibly multi-line message (a TOML or JSON parser's) onto one line.
std::string one_line(const std::string& text);

}  // namespace whirlbench::cli
