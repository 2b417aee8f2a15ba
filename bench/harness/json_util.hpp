// JSON helpers shared by the harness: canonical text and stable identities, finite-or-null
// numbers, atomic file writes, and the JSON form of the core Scene and of EngineSettings.
#pragma once

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::harness {

using json = nlohmann::json;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Compact text with object keys sorted (nlohmann's default object is an ordered std::map), numbers
// in their shortest round-trip form: equal values give equal text, on every machine.
std::string canonical(const json& j);

// 16 hex digits: FNV-1a (64 bit) of canonical(j). Names a case in results, resume and shards.
std::string stable_id(const json& j);

// A number, or null when it is not finite (JSON has no NaN or infinity).
json number(double x);
// j[key] as a double; NaN when absent or null.
double number_at(const json& j, const std::string& key);

// Creates the directory if needed, then writes atomically (common/atomic_file.hpp: a temporary
// file in the same directory, fsync, rename), so a reader never sees a half-written file.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
std::string read_text_file(const std::filesystem::path& path);
// JSON text (`source` names it in messages), or a file's; text that is not JSON, or holds a
// number no double holds (1e400), throws InvalidParameter naming the source.
json parse_json_text(const std::string& text, const std::string& source);
json read_json_file(const std::filesystem::path& path);

// The core Scene in SI units (keys name the field; units in core/scene.hpp). This is the
// canonical form a case's identity is hashed from: exactly the Scene's fields, sorted, nothing
// derived (common/scene_io's scene JSON adds units and scaled groups for people to read).
json to_json(const Scene& s);
Scene scene_from_json(const json& j);
json to_json(const engines::EngineSettings& s);
engines::EngineSettings settings_from_json(const json& j);

// Fixed-notation text for labels and tables ("%.*g").
std::string fmt_g(double x, int digits = 4);

}  // namespace whirlbench::harness
