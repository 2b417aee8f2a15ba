#include "harness/json_util.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::harness {

std::string canonical(const json& j) {
  return j.dump();
}

std::string stable_id(const json& j) {
  // FNV-1a, 64 bit (offset basis and prime from the FNV reference).
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : canonical(j)) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

json number(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

double number_at(const json& j, const std::string& key) {
  if (!j.is_object()) return kNaN;
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return kNaN;
  return it->get<double>();
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const auto dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::filesystem::create_directories(dir);
  cli::write_file_atomically(path, content);
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json parse_json_text(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number no double holds (1e400): both bad input.
    throw InvalidParameter("file", source, std::string("valid JSON (") + e.what() + ")");
  }
}

json read_json_file(const std::filesystem::path& path) {
  return parse_json_text(read_text_file(path), path.string());
}

json to_json(const Scene& s) {
  return json{{"mass", s.mass},
              {"disk_radius", s.disk_radius},
              {"bore_radius", s.bore_radius},
              {"contact_stiffness", s.contact_stiffness},
              {"contact_damping", s.contact_damping},
              {"friction", s.friction},
              {"spin", s.spin},
              {"bending_frequency", s.bending_frequency},
              {"bending_damping", s.bending_damping},
              {"initial",
               {{"rho", s.initial.rho},
                {"theta", s.initial.theta},
                {"rho_dot", s.initial.rho_dot},
                {"theta_dot", s.initial.theta_dot}}}};
}

Scene scene_from_json(const json& j) {
  Scene s;
  s.mass = j.at("mass").get<double>();
  s.disk_radius = j.at("disk_radius").get<double>();
  s.bore_radius = j.at("bore_radius").get<double>();
  s.contact_stiffness = j.at("contact_stiffness").get<double>();
  s.contact_damping = j.at("contact_damping").get<double>();
  s.friction = j.at("friction").get<double>();
  s.spin = j.at("spin").get<double>();
  s.bending_frequency = j.at("bending_frequency").get<double>();
  s.bending_damping = j.at("bending_damping").get<double>();
  const auto& i = j.at("initial");
  s.initial.rho = i.at("rho").get<double>();
  s.initial.theta = i.at("theta").get<double>();
  s.initial.rho_dot = i.at("rho_dot").get<double>();
  s.initial.theta_dot = i.at("theta_dot").get<double>();
  return s;
}

json to_json(const engines::EngineSettings& s) {
  json j{{"time_step", s.time_step},
         {"mapping", engines::to_string(s.mapping)},
         {"bore", engines::to_string(s.bore)},
         {"facets", s.facets},
         {"solver_iterations", s.solver_iterations},
         {"variant", s.variant},
         {"reference_rtol", s.reference_rtol}};
  // Written only when set (not their defaults), so that the cases of earlier runs keep their ids
  // (a case's id hashes these settings).
  const engines::EngineSettings defaults;
  if (s.friction_transition_speed != defaults.friction_transition_speed) {
    j["friction_transition_speed"] = s.friction_transition_speed;
  }
  if (s.integrator_accuracy != defaults.integrator_accuracy) {
    j["integrator_accuracy"] = s.integrator_accuracy;
  }
  return j;
}

engines::EngineSettings settings_from_json(const json& j) {
  engines::EngineSettings s;
  s.time_step = j.at("time_step").get<double>();
  // A case's step is resolved where the case is made (h_over_T * T, make_settings): a record or a
  // request with another is refused here, naming it, rather than resolved again below.
  if (!(s.time_step > 0.0) || !std::isfinite(s.time_step)) {
    throw InvalidParameter("case.settings.time_step", s.time_step, "(0, inf) s (a resolved step)");
  }
  s.mapping = engines::parse_contact_mapping(j.at("mapping").get<std::string>());
  s.bore = engines::parse_bore_kind(j.at("bore").get<std::string>());
  s.facets = j.at("facets").get<int>();
  s.solver_iterations = j.at("solver_iterations").get<int>();
  s.variant = j.at("variant").get<std::string>();
  s.reference_rtol = j.at("reference_rtol").get<double>();
  if (j.contains("friction_transition_speed")) {
    s.friction_transition_speed = j.at("friction_transition_speed").get<double>();
  }
  if (j.contains("integrator_accuracy")) {
    s.integrator_accuracy = j.at("integrator_accuracy").get<double>();
  }
  return s;
}

std::string fmt_g(double x, int digits) {
  if (!std::isfinite(x)) return std::isnan(x) ? "n/a" : (x > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

}  // namespace whirlbench::harness
