#include "whirlbench/core/outcome.hpp"

#include "name_table.hpp"

namespace whirlbench {
namespace {

constexpr detail::NameTable<Outcome, 6> kNames{{{
    {Outcome::rolling_precession, "rolling_precession"},
    {Outcome::loss_of_contact, "loss_of_contact"},
    {Outcome::grazing_orbit, "grazing_orbit"},
    {Outcome::persistent_impacts, "persistent_impacts"},
    {Outcome::undecided, "undecided"},
    {Outcome::unhealthy, "unhealthy"},
}}};

}  // namespace

std::string_view to_string(Outcome outcome) {
  return kNames.name(outcome, "undecided");
}

std::optional<Outcome> parse_outcome(std::string_view text) {
  return kNames.parse(text);
}

}  // namespace whirlbench
