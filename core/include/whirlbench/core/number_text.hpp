// Numbers as text that reads back as the same double (messages, reprs, files written to be read
// again).
#pragma once

#include <string>

namespace whirlbench {

// `value` with 17 significant digits in the stream's shortest (%g) style: enough for any double
// to read back exactly.
std::string exact_number_text(double value);

}  // namespace whirlbench
