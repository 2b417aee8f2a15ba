#include "whirlbench/core/outcome.hpp"

#include <array>
#include <utility>

namespace whirlbench {
namespace {

constexpr std::array<std::pair<Outcome, std::string_view>, 6> kNames{{
    {Outcome::rolling_precession, "rolling_precession"},
    {Outcome::loss_of_contact, "loss_of_contact"},
    {Outcome::grazing_orbit, "grazing_orbit"},
    {Outcome::persistent_impacts, "persistent_impacts"},
    {Outcome::undecided, "undecided"},
    {Outcome::unhealthy, "unhealthy"},
}};

}  // namespace

std::string_view to_string(Outcome outcome) {
  for (const auto& [o, name] : kNames) {
    if (o == outcome) return name;
  }
  return "undecided";
}

std::optional<Outcome> parse_outcome(std::string_view text) {
  for (const auto& [o, name] : kNames) {
    if (name == text) return o;
  }
  return std::nullopt;
}

}  // namespace whirlbench
