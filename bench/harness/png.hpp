// Decoding PNG images to check that a plot or a screenshot actually drew something (libpng when
// the build found it; png_support() says whether it did).
#pragma once

#include <string>

namespace whirlbench::harness {

struct ImageStats {
  bool decoded = false;
  std::string error;
  int width = 0, height = 0;
  int distinct_colours = 0;              // among the pixels (capped at 4096)
  double non_background_fraction = 0.0;  // pixels differing from the top-left pixel
  // A drawn image: at least 3 colours and 0.5 % of the pixels off the background.
  bool drawn() const { return decoded && distinct_colours >= 3 && non_background_fraction > 0.005; }
};

bool png_support();
ImageStats png_stats(const std::string& png_bytes);

}  // namespace whirlbench::harness
