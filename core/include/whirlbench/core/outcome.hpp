// The one vocabulary of outcomes used by the reference, the engines and the experiments.
#pragma once

#include <optional>
#include <string_view>

namespace whirlbench {

enum class Outcome {
  rolling_precession,  // continuous contact, sticking, with positive friction margin
  loss_of_contact,     // the flight after the last contact never returns
  grazing_orbit,  // xi = 0 and |v_inf| omega_bar <= 1: the orbit touches the wall, never presses
  persistent_impacts,  // impacts go on without accumulating into contact (e.g. eta = 0)
  undecided,           // a limit on impacts or time was reached first
  unhealthy,           // an engine's run failed a health check
};

std::string_view to_string(Outcome outcome);
std::optional<Outcome> parse_outcome(std::string_view text);

}  // namespace whirlbench
