#include "common/scene_io.hpp"

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/bad_input.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/number_text.hpp"

namespace whirlbench::cli {
namespace {

struct Field {
  const char* name;
  const char* unit;
  double Scene::*member;
};

constexpr std::array<Field, 9> kFields{{
    {"mass", "kg", &Scene::mass},
    {"disk_radius", "m", &Scene::disk_radius},
    {"bore_radius", "m", &Scene::bore_radius},
    {"contact_stiffness", "N/m", &Scene::contact_stiffness},
    {"contact_damping", "1 (damping ratio eta)", &Scene::contact_damping},
    {"friction", "1 (Coulomb coefficient mu)", &Scene::friction},
    {"spin", "rad/s (negative by convention)", &Scene::spin},
    {"bending_frequency", "rad/s", &Scene::bending_frequency},
    {"bending_damping", "1 (damping ratio xi)", &Scene::bending_damping},
}};

struct InitialField {
  const char* name;
  const char* unit;
  double InitialState::*member;
};

constexpr std::array<InitialField, 4> kInitialFields{{
    {"rho", "m", &InitialState::rho},
    {"theta", "rad", &InitialState::theta},
    {"rho_dot", "m/s", &InitialState::rho_dot},
    {"theta_dot", "rad/s", &InitialState::theta_dot},
}};

template <class Fields>
std::string key_list(const Fields& fields) {
  std::string out;
  for (const auto& f : fields) {
    if (!out.empty()) out += ", ";
    out += f.name;
  }
  return out;
}

std::string where(const std::string& source, const toml::node& node) {
  const auto& begin = node.source().begin;
  if (!begin) return "'" + source + "'";
  return "'" + source + "' line " + std::to_string(begin.line);
}

double toml_number(const std::string& source, const std::string& key, const toml::node& node) {
  // -0 is 0: a signed zero would flip signs downstream (e.g. a negative contact duration).
  if (const auto* f = node.as_floating_point()) return f->get() == 0.0 ? 0.0 : f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  std::ostringstream type;
  type << node.type();
  throw BadInput("scene file " + where(source, node) + ": key '" + key +
                 "' must be a number (SI), found " + type.str());
}

std::string round_trip(double value) {
  std::string s = exact_number_text(value);
  // TOML floats need a decimal point or exponent; "1" would read back as an integer (accepted,
  // but a float keeps the file's meaning plain).
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string first_non_ascii(std::string_view text) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    const auto byte = static_cast<unsigned char>(ch);
    const bool crlf = ch == '\r' && i + 1 < text.size() && text[i + 1] == '\n';
    const bool control = (byte < 0x20 && ch != '\t' && ch != '\n' && !crlf) || byte == 0x7F;
    if (byte >= 0x80 || control) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", byte);
      return "line " + std::to_string(line) + ", column " + std::to_string(column) + " (byte " +
             hex + ")";
    }
    if (ch == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "";
}

Scene parse_scene_toml(std::string_view text, const std::string& source) {
  if (const std::string at = first_non_ascii(text); !at.empty()) {
    throw BadInput("scene file '" + source + "' has a byte outside printable ASCII at " + at +
                   ": scene files are ASCII TOML (tab, LF and CR LF the only control characters)");
  }
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    throw BadInput("scene file '" + source + "' is not valid TOML (line " +
                   std::to_string(begin.line) + ", column " + std::to_string(begin.column) +
                   "): " + std::string(e.description()));
  }

  Scene scene;
  std::array<bool, kFields.size()> seen{};
  bool initial_seen = false;
  for (auto&& [key_node, node] : table) {
    const std::string key(key_node.str());
    if (key == "initial") {
      const auto* initial = node.as_table();
      if (!initial) {
        throw BadInput("scene file " + where(source, node) +
                       ": 'initial' must be a table ([initial])");
      }
      initial_seen = true;
      std::array<bool, kInitialFields.size()> iseen{};
      for (auto&& [ikey_node, inode] : *initial) {
        const std::string ikey(ikey_node.str());
        std::size_t i = 0;
        while (i < kInitialFields.size() && ikey != kInitialFields[i].name) ++i;
        if (i == kInitialFields.size()) {
          throw BadInput("scene file " + where(source, inode) + ": unknown key 'initial." + ikey +
                         "' (valid keys in [initial]: " + key_list(kInitialFields) + ")");
        }
        scene.initial.*(kInitialFields[i].member) = toml_number(source, "initial." + ikey, inode);
        iseen[i] = true;
      }
      for (std::size_t i = 0; i < kInitialFields.size(); ++i) {
        if (!iseen[i]) {
          throw BadInput("scene file '" + source + "': missing key 'initial." +
                         kInitialFields[i].name + "' (" + kInitialFields[i].unit +
                         "): [initial] must give " + key_list(kInitialFields));
        }
      }
      continue;
    }
    std::size_t i = 0;
    while (i < kFields.size() && key != kFields[i].name) ++i;
    if (i == kFields.size()) {
      throw BadInput("scene file " + where(source, node) + ": unknown key '" + key +
                     "' (valid keys: " + key_list(kFields) + ", [initial])");
    }
    scene.*(kFields[i].member) = toml_number(source, key, node);
    seen[i] = true;
  }
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    if (!seen[i]) {
      throw BadInput("scene file '" + source + "': missing key '" + kFields[i].name + "' (" +
                     kFields[i].unit + ")");
    }
  }
  if (!initial_seen) scene.initial = InitialState{};
  validate(scene);
  return scene;
}

std::string read_input_file(const std::filesystem::path& path, const std::string& what,
                            std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symbolic links
  if (ec || !fs::exists(st)) {
    throw BadInput(what + " '" + path.string() + "' does not exist");
  }
  if (!fs::is_regular_file(st)) {
    const char* kind = fs::is_directory(st)        ? "a directory"
                       : fs::is_character_file(st) ? "a character device"
                       : fs::is_block_file(st)     ? "a block device"
                       : fs::is_fifo(st)           ? "a pipe"
                       : fs::is_socket(st)         ? "a socket"
                                                   : "not a file";
    throw BadInput(what + " '" + path.string() + "' is " + kind + ", not a regular file");
  }
  const auto size = fs::file_size(path, ec);
  if (ec) throw BadInput(what + " '" + path.string() + "' cannot be read: " + ec.message());
  if (size > max_bytes) {
    throw BadInput(what + " '" + path.string() + "' is " + std::to_string(size) +
                   " bytes; at most " + std::to_string(max_bytes) + " bytes are read");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(what + " '" + path.string() + "' cannot be read");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw BadInput(what + " '" + path.string() + "' cannot be read");
  return text;
}

Scene read_scene_file(const std::filesystem::path& path) {
  return parse_scene_toml(read_input_file(path, "scene file", kMaxSceneFileBytes), path.string());
}

std::string scene_to_toml(const Scene& scene) {
  std::string out = "# whirlbench scene (SI units)\n";
  for (const auto& f : kFields) {
    out += std::string(f.name) + " = " + round_trip(scene.*(f.member)) + "  # " + f.unit + "\n";
  }
  out += "\n[initial]\n";
  for (const auto& f : kInitialFields) {
    out += std::string(f.name) + " = " + round_trip(scene.initial.*(f.member)) + "  # " + f.unit +
           "\n";
  }
  return out;
}

Json scene_to_json(const Scene& scene) {
  Json j = Json::object();
  Json units = Json::object();
  for (const auto& f : kFields) {
    set_number(j, f.name, scene.*(f.member));
    units[f.name] = f.unit;
  }
  Json initial = Json::object();
  for (const auto& f : kInitialFields) {
    set_number(initial, f.name, scene.initial.*(f.member));
    units[std::string("initial.") + f.name] = f.unit;
  }
  j["initial"] = initial;
  j["units"] = units;
  Json scaled = Json::object();
  set_number(scaled, "mu", scene.friction);
  set_number(scaled, "eta", scene.contact_damping);
  set_number(scaled, "xi", scene.bending_damping);
  set_number(scaled, "omega_bar", scene.omega_bar());
  set_number(scaled, "kappa", scene.kappa());
  set_number(scaled, "alpha", scene.alpha(), "mu = 0: alpha = xi / mu is unbounded");
  set_number(scaled, "beta", scene.beta(), "mu = 0: beta = sqrt(1 + alpha^2) is unbounded");
  set_number(scaled, "radius_ratio", scene.radius_ratio());
  scaled["definitions"] = {
      {"omega_bar", "r |omega| / ((R - r) omegaB)"},
      {"kappa", "K / (M omegaB^2)"},
      {"alpha", "xi / mu"},
      {"beta", "sqrt(1 + alpha^2)"},
      {"radius_ratio", "r / (R - r)"},
  };
  j["scaled"] = scaled;
  return j;
}

Scene scene_from_json(const Json& json) {
  if (!json.is_object()) throw BadInput("scene JSON must be an object");
  Scene scene;
  auto number = [](const Json& v, const std::string& key) {
    if (!v.is_number()) throw BadInput("scene JSON: '" + key + "' must be a number (SI)");
    return v.get<double>();
  };
  for (const auto& f : kFields) {
    if (!json.contains(f.name)) {
      throw BadInput(std::string("scene JSON: missing key '") + f.name + "' (" + f.unit + ")");
    }
    scene.*(f.member) = number(json.at(f.name), f.name);
  }
  for (auto it = json.begin(); it != json.end(); ++it) {
    const std::string& key = it.key();
    if (key == "units" || key == "scaled" || key == "initial") continue;
    bool known = false;
    for (const auto& f : kFields) known = known || key == f.name;
    if (!known) {
      throw BadInput("scene JSON: unknown key '" + key + "' (valid keys: " + key_list(kFields) +
                     ", initial, units, scaled)");
    }
  }
  scene.initial = InitialState{};
  if (json.contains("initial")) {
    const Json& initial = json.at("initial");
    if (!initial.is_object()) throw BadInput("scene JSON: 'initial' must be an object");
    for (auto it = initial.begin(); it != initial.end(); ++it) {
      std::size_t i = 0;
      while (i < kInitialFields.size() && it.key() != kInitialFields[i].name) ++i;
      if (i == kInitialFields.size()) {
        throw BadInput("scene JSON: unknown key 'initial." + it.key() +
                       "' (valid keys: " + key_list(kInitialFields) + ")");
      }
      scene.initial.*(kInitialFields[i].member) = number(*it, "initial." + it.key());
    }
  }
  validate(scene);
  return scene;
}

}  // namespace whirlbench::cli
