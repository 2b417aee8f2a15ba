#include "common/bad_input.hpp"

namespace whirlbench::cli {

std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool pending_space = false;
  for (char c : text) {
    if (c == '\n' || c == '\r' || c == '\t') {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space && c != ' ') out += ' ';
    pending_space = false;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

BadInput::BadInput(const std::string& message) : std::runtime_error(one_line(message)) {}

}  // namespace whirlbench::cli
