// The law of flight between impacts (paper Section 3, eq 11, Appendix B).
// Between impacts the disk centre obeys the isotropic damped oscillator z'' + 2 xi z' + z = 0
// (scaled units, z = x + i y, |z| = 1 at the wall). Conventions: core/conventions.hpp.
#pragma once

#include <optional>
#include <string>

namespace whirlbench {

enum class FlightMethod {
  exact,               // closed-form damped oscillator, next root of |z| = 1 bracketed
  appendix_b,          // Appendix B with its typos corrected and the damped frequency used
  appendix_b_printed,  // Appendix B evaluated literally where it can be
};
std::string to_string(FlightMethod method);

struct FlightOutcome {
  bool impact = false;   // false: the flight never returns to the wall (loss of contact)
  double tau = 0.0;      // scaled flight time to the next impact (0 when impact is false)
  double u_minus = 0.0;  // normal speed at the next impact, / (r |omega|)
  double v_minus = 0.0;  // tangential velocity at the next impact, / (r |omega|)
  double dtheta = 0.0;   // azimuth travelled during the flight (rad)
  bool evaluable = true;  // appendix_b_printed only: false when the printed formulas cannot be
  std::string note;       // evaluated (why), or other remarks on the result
};

// The flight map from just after an impact at the wall (u+, v+) to just before the next.
// Requires xi in [0, 1), omega_bar > 0, u+ >= 0, finite values.
FlightOutcome flight_map(double xi, double omega_bar, double u_plus, double v_plus,
                         FlightMethod method = FlightMethod::exact);

// The free flight from an arbitrary scaled state (x, y, vx, vy) (bore frame, |z| may be < 1 or,
// just after a contact exit, slightly > 1): the first time tau > 0 at which |z| reaches 1 moving
// outward (|z|' > 0), found by bracketing between the closed-form extrema of |z|^2 (never a missed
// return, never a false one), or std::nullopt if the flight never returns (loss of contact).
// The disk is assumed to stay free: contact forces are the caller's business.
struct FreeFlightState {
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;
};
std::optional<double> next_wall_crossing(double xi, const FreeFlightState& s);
// The closed-form free flight: the state after scaled time tau.
FreeFlightState propagate_free_flight(double xi, const FreeFlightState& s, double tau);

// Eq 11 (xi = 0): (u-, v-) of the next impact equal (u+, v+).
FlightOutcome flight_undamped(double omega_bar, double u_plus, double v_plus);

}  // namespace whirlbench
