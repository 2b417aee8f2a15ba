// Per-plugin set-up shared by the engine suites of tests/engines: the build tree's engine
// plugins (the folder WHIRLBENCH_TEST_PLUGIN_DIR, which each suite's CMake target defines), their
// variants as test parameters, the gtest names of both, and the number format of the
// "[measured]" lines.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "whirlbench/engines/registry.hpp"

namespace whirlbench::test {

// The engine plugins found in the build tree's plugin folder, loaded once per process.
inline const engines::Registry& plugin_registry() {
  static const engines::Registry r = engines::Registry::discover({WHIRLBENCH_TEST_PLUGIN_DIR});
  return r;
}

// One variant of one engine plugin.
struct VariantCase {
  std::string engine;
  std::string variant;  // "" selects the default variant
  // "<engine>" for the default variant, "<engine>:<variant>" otherwise.
  std::string label() const { return variant.empty() ? engine : engine + ":" + variant; }
};

// gtest prints a failing case's parameter with this (not as raw bytes).
inline void PrintTo(const VariantCase& c, std::ostream* os) {
  *os << c.label();
}

// Every variant of every plugin found whose capabilities `keep` accepts (every variant when
// `keep` is empty). The default variant is selected by "" (its name, when it has one, selects
// it too).
inline std::vector<VariantCase> variant_cases(
    const std::function<bool(const engines::Capabilities&)>& keep = {}) {
  std::vector<VariantCase> out;
  for (const std::string& name : plugin_registry().engine_names()) {
    const engines::EngineInfo info = plugin_registry().info(name);
    for (std::size_t i = 0; i < info.variants.size(); ++i) {
      if (keep && !keep(info.variants[i].capabilities)) continue;
      out.push_back({name, i == 0 ? std::string() : info.variants[i].name});
    }
  }
  return out;
}

// A gtest name: every character but letters and digits becomes '_'.
inline std::string test_identifier(std::string n) {
  for (char& ch : n) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return n;
}

// The gtest name of a suite instantiated per engine name.
inline std::string engine_test_name(const ::testing::TestParamInfo<std::string>& i) {
  return test_identifier(i.param);
}

// x with `precision` significant digits, as the "[measured]" lines print it.
inline std::string fmt(double x, int precision = 6) {
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

}  // namespace whirlbench::test
