#include "harness/png.hpp"

#include <cstdint>
#include <unordered_set>
#include <vector>

#ifdef WHIRLBENCH_HAVE_PNG
#include <png.h>
#endif

namespace whirlbench::harness {

bool png_support() {
#ifdef WHIRLBENCH_HAVE_PNG
  return true;
#else
  return false;
#endif
}

ImageStats png_stats(const std::string& bytes) {
  ImageStats s;
#ifdef WHIRLBENCH_HAVE_PNG
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    s.error = image.message;
    return s;
  }
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) {
    s.error = image.message;
    png_image_free(&image);
    return s;
  }
  s.decoded = true;
  s.width = static_cast<int>(image.width);
  s.height = static_cast<int>(image.height);
  const std::size_t n = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  if (n == 0) return s;
  auto rgb = [&](std::size_t i) {
    return (static_cast<std::uint32_t>(px[4 * i]) << 16) |
           (static_cast<std::uint32_t>(px[4 * i + 1]) << 8) | px[4 * i + 2];
  };
  const std::uint32_t bg = rgb(0);
  std::unordered_set<std::uint32_t> colours;
  std::size_t other = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = rgb(i);
    if (colours.size() < 4096) colours.insert(c);
    other += c != bg;
  }
  s.distinct_colours = static_cast<int>(colours.size());
  s.non_background_fraction = static_cast<double>(other) / static_cast<double>(n);
#else
  (void)bytes;
  s.error = "built without libpng";
#endif
  return s;
}

}  // namespace whirlbench::harness
