// Fuzz target: the scene file reader (common/scene_io.hpp, `--scene FILE` of every `reference`
// command). Bad input is documented to throw BadInput (syntax, keys, types) or InvalidParameter
// (a value out of range, from whirlbench::validate); anything else is a finding. A scene that is
// read must also survive the round trip scene_to_toml -> parse_scene_toml exactly, and its JSON
// form (scene_to_json -> scene_from_json) likewise.
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/bad_input.hpp"
#include "common/scene_io.hpp"
#include "fuzz_target.hpp"
#include "whirlbench/core/errors.hpp"

namespace {

bool same(const whirlbench::Scene& a, const whirlbench::Scene& b) {
  return a.mass == b.mass && a.disk_radius == b.disk_radius && a.bore_radius == b.bore_radius &&
         a.contact_stiffness == b.contact_stiffness && a.contact_damping == b.contact_damping &&
         a.friction == b.friction && a.spin == b.spin &&
         a.bending_frequency == b.bending_frequency && a.bending_damping == b.bending_damping &&
         a.initial.rho == b.initial.rho && a.initial.theta == b.initial.theta &&
         a.initial.rho_dot == b.initial.rho_dot && a.initial.theta_dot == b.initial.theta_dot;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace whirlbench;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Scene scene;
  try {
    scene = cli::parse_scene_toml(text, "fuzz.toml");
  } catch (const cli::BadInput&) {
    return 0;
  } catch (const InvalidParameter&) {
    return 0;
  }
  // Accepted: the writers must give back the same scene, without any exception.
  if (!same(cli::parse_scene_toml(cli::scene_to_toml(scene), "round-trip.toml"), scene)) {
    std::abort();
  }
  if (!same(cli::scene_from_json(cli::scene_to_json(scene)), scene)) std::abort();
  return 0;
}
