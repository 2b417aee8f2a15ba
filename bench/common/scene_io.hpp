// Scene files and scene JSON.
//
// A scene file is TOML in SI units with the Scene struct's field names (core/scene.hpp):
//
//   mass = 1.0                 # kg
//   disk_radius = 0.5          # m
//   bore_radius = 0.6          # m, > disk_radius
//   contact_stiffness = 1.0e6  # N/m
//   contact_damping = 0.1      # eta, damping ratio in [0, 1)
//   friction = 0.2             # mu, >= 0
//   spin = -4.0                # omega (rad/s), negative by convention
//   bending_frequency = 10.0   # omegaB (rad/s)
//   bending_damping = 0.1      # xi, damping ratio in [0, 1)
//   [initial]                  # optional: the disk centre at rest at the bore centre if absent
//   rho = 0.0                  # m
//   theta = 0.0                # rad, positive in the rolling direction
//   rho_dot = 0.0              # m/s, positive outward
//   theta_dot = 0.0            # rad/s
//
// Every top-level field is required (a scene states its physics); if [initial] is present, all
// four of its fields are. Integers are accepted for numbers. An unknown key, a missing key, a
// value of the wrong type, a syntax error or an unreadable file throws BadInput naming the file
// and the key; the values are then checked by whirlbench::validate, which throws InvalidParameter
// naming the field, its value and the valid range.
//
// Scene JSON (scene_to_json) holds the same fields, an "initial" object, a "units" object giving
// each field's unit, and a "scaled" object with the derived dimensionless groups (mu, eta, xi,
// omega_bar, kappa, alpha, beta, radius_ratio). scene_from_json reads the SI fields back and
// ignores "units" and "scaled" (they are derived).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "common/json_output.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/scene.hpp"

namespace whirlbench::cli {

// A scene file is under 1 kB; larger files (up to 1 MiB, comments) are read, anything larger is
// refused before it is read.
inline constexpr std::uintmax_t kMaxSceneFileBytes = 1u << 20;
// The text of an input file: a regular file (after symbolic links) of at most max_bytes. Throws
// BadInput naming `what` and the path otherwise ("scene file '/tmp' is a directory, not a regular
// file", "... is a character device ..."), so that a device or a directory never hangs or
// misleads a reader.
std::string read_input_file(const std::filesystem::path& path, const std::string& what,
                            std::uintmax_t max_bytes);
Scene read_scene_file(const std::filesystem::path& path);
// `source` names the text in error messages (a file name).
Scene parse_scene_toml(std::string_view text, const std::string& source = "scene");
// The position of the first byte of `text` that is not printable 7-bit ASCII, tab, LF or CR LF
// (TOML allows no other control character), as "line L, column C (byte 0xNN)", or "" when there
// is none. TOML read here must be such ASCII: the TOML library (toml++ 3.3) reaches
// __builtin_unreachable, undefined behaviour, on characters U+00A1..U+0499 wherever it looks for
// whitespace, and fails an internal assertion on a NUL and lone CR in a table header (both found
// by the scene_toml and config_toml fuzz targets under UBSan).
std::string first_non_ascii(std::string_view text);
// A scene file that parse_scene_toml reads back exactly (numbers printed round-trip).
std::string scene_to_toml(const Scene& scene);

Json scene_to_json(const Scene& scene);
Scene scene_from_json(const Json& json);

}  // namespace whirlbench::cli
