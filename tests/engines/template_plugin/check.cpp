// The last step of the template-folder test (follow_procedure.cmake): the Registry, reading
// WHIRLBENCH_ENGINE_PATH, lists the copied engine under its new name from the copy's plugin
// folder, shadows no plugin (a copy that kept the template's name would shadow the build tree's
// reference), and the copy runs one case: an impact on the documented scene, sample for sample
// the run of the template it was copied from (the same code; its numbers come from the core).
//   engines_template_check <name> <plugin folder>
// Prints what it found; exit 0 when every check holds, 1 otherwise.
#include <cstdio>
#include <exception>
#include <string>

#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/run.hpp"

namespace {

using namespace whirlbench::engines;

bool check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  return ok;
}

// The documented scene (default ScaledParameters), the disk leaving the centre outward at
// (R - r) omegaB: it reaches the wall and rebounds within the run's 1 s (10 bending radians).
RunSummary run_one_case(Engine& engine) {
  whirlbench::Scene scene = whirlbench::Scene::from_scaled(whirlbench::ScaledParameters{});
  scene.initial.rho = 0.5 * scene.gap();
  scene.initial.rho_dot = scene.gap() * scene.bending_frequency;
  RunOptions options;
  options.duration = 1.0;
  options.stop_on_outcome = false;
  return run_engine(engine, scene, EngineSettings{}, options);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: engines_template_check <name> <plugin folder>\n");
    return 2;
  }
  const std::string name = argv[1], folder = argv[2];
  try {
    const Registry registry = Registry::discover();
    bool ok = true;
    bool listed = false;
    for (const PluginRecord& p : registry.plugins()) {
      std::printf("plugin %s (%s): %s\n", p.name.c_str(), p.path.c_str(),
                  p.loaded ? "loaded" : p.error.c_str());
      if (p.name == name && p.loaded && p.path.rfind(folder, 0) == 0) listed = true;
      if (p.error.find("shadowed") != std::string::npos) {
        ok &= check(false, p.path + " is not shadowed");
      }
    }
    ok &= check(listed, "'" + name + "' is loaded from " + folder);
    ok &= check(registry.has("reference"), "the build tree's reference is still listed");
    if (!listed || !registry.has("reference")) return 1;

    auto copy = registry.create(name);
    ok &= check(copy->info().name == name, "info().name is '" + copy->info().name + "'");
    const RunSummary ran = run_one_case(*copy);
    auto original = registry.create("reference");
    const RunSummary expected = run_one_case(*original);
    ok &= check(ran.steps > 0 && ran.steps == expected.steps,
                "one case run: " + std::to_string(ran.steps) + " steps (template " +
                    std::to_string(expected.steps) + ")");
    ok &= check(ran.contact_points.steps_in_contact > 0, "the case reaches the wall");
    ok &= check(ran.sample_hash == expected.sample_hash,
                "its samples are the template's, bit for bit");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "engines_template_check: %s\n", e.what());
    return 1;
  }
}
