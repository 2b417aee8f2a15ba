// The law of flight between impacts (paper Section 3, eq 11, Appendix B).
//
// Conventions (core/conventions.hpp): scaled lengths by R - r, time tau = omegaB t. Between
// impacts the disk centre obeys the isotropic damped oscillator z'' + 2 xi z' + z = 0 (eqs 1-2
// with F = 0; z = x + i y, |z| = 1 at the wall). A flight starts just after an impact at z = 1
// (theta = 0) with velocity (-u+ omega_bar, v+ omega_bar): inward normal speed u+ omega_bar and
// tangential velocity v+ omega_bar in the rolling direction (+y). It ends at the first outward
// crossing of |z| = 1, where u- = (z . z') / omega_bar > 0 and v- = (z x z') / omega_bar. The
// angular momentum z x z' obeys (z x z')' = -2 xi (z x z') exactly, so v- = v+ exp(-2 xi tau)
// for every method, and the azimuth sweeps monotonically, by at most pi (a flight is shorter than
// half a damped period pi / sqrt(1 - xi^2)).
//
// Appendix B, derived again from the oscillator: with frequency omegaB taken for the damped one,
// z = e^{-xi tau} w, w = (cos tau - X sin tau, Y sin tau), X = u+ omega_bar - xi (positive inward
// speed less xi), Y = v+ omega_bar, S = X^2 + Y^2, so that, with theta = 2 tau,
//   2 e^{2 xi tau} |z|^2 = (1 - S) cos theta - 2 X sin theta + (1 + S)                  (*)
// This w solves z'' + 2 xi z' + (1 + xi^2) z = 0, not the model: an O(xi^2) error. The paper's
// typos, confirmed by this derivation (see also the notes on the paper):
//   1. eqs 26-27 print +2X sin where (*) has -2X sin;
//   2. eq 28's prefactor omega_bar/2 must be 1/(2 omega_bar) (the bracket is omega_bar u- times
//      2 e^{2 xi tau}); as printed it gives v- = omega_bar^2 v+ at xi = 0, violating eq 11;
//   3. eq 26's Z: the extrema of |z|^2 are at t = tan(theta/2) solving
//      (xi S - X) t^2 + (1 - S - 2 xi X) t + (xi + X) = 0, not the printed A, B (with Y as the
//      constant term); a negative discriminant means |z| never rises again: no impact;
//   4. the heading "in the most general case with damping, eta != 0" should read xi != 0;
//   5. the O(xi^2) error disappears when time is scaled by the damped frequency:
//      s = sqrt(1 - xi^2) tau turns the model into z_ss + 2 xi' z_s + (1 + xi'^2) z = 0 with
//      xi' = xi / sqrt(1 - xi^2), which (*) solves exactly; so X, Y and xi are divided by
//      sqrt(1 - xi^2), the flight time in tau is s_F / sqrt(1 - xi^2) (eq 27's 2 tau_F reads
//      2 sqrt(1 - xi^2) tau_F), and eq 28's prefactor is multiplied by sqrt(1 - xi^2).
// The printed eq 26 evaluates its exponential at Z + 2 pi (one period of theta later), as if
// Z, from an arctangent in (-pi, pi), were the maximum's phase one period early. The corrected
// test uses the maximum that follows the start in (0, 2 pi]: |z| decreases after the impact, so
// the first extremum is a minimum and the second a maximum; successive maxima of |z|^2 decrease
// as e^{-2 xi tau}, so if that one is inside the wall the flight never returns.
// Finding beyond the notes: as printed, Z is undefined (B^2 - 4 A Y < 0) for 97% of flights with
// v+ > 0 on a broad grid (xi 0.01-0.46, omega_bar 0.3-10, u+ 1e-3-4), i.e. for the forward-whirl
// flights that lead to precession; where it can be evaluated (mostly v+ < 0) its verdict is right
// 59% of the time, 32% of all flights (the notes' "about a third").
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace whirlbench {

enum class FlightMethod {
  exact,               // closed-form damped oscillator, next root of |z| = 1 bracketed
  appendix_b,          // Appendix B with its typos corrected and the damped frequency used
  appendix_b_printed,  // Appendix B evaluated literally where it can be
};
std::string to_string(FlightMethod method);
// The method named `text` (a name to_string gives), std::nullopt for any other text.
std::optional<FlightMethod> parse_flight_method(std::string_view text);

struct FlightOutcome {
  bool impact = false;    // false: the flight never returns to the wall (loss of contact)
  double tau = 0.0;       // scaled flight time to the next impact (0 when impact is false)
  double u_minus = 0.0;   // normal speed at the next impact, / (r |omega|)
  double v_minus = 0.0;   // tangential velocity at the next impact, / (r |omega|)
  double dtheta = 0.0;    // azimuth travelled during the flight (rad), sign of v+
  bool evaluable = true;  // appendix_b_printed only: false when the printed formulas cannot be
  std::string note;       // evaluated (why), or other remarks on the result
};

// The flight map from just after an impact at the wall (u+, v+) to just before the next.
// Requires 0 <= xi < 1, omega_bar > 0, u+ >= 0, v+ finite; throws InvalidParameter otherwise.
// u+ = 0 is a tangential start: if |v+| omega_bar > 1 (or = 1 with xi = 0) the orbit presses on
// the wall and there is no flight (impact with tau = 0, u- = 0, v- = v+, and a note).
// exact: built on next_wall_crossing / propagate_free_flight below. A shallow flight (inward
// speed u+ omega_bar < 1e-2) dips inside the wall by only ~(u+ omega_bar)^2, below what |z|^2 - 1
// computed from z can resolve (relative error ~1e-16 / (u+ omega_bar)^2; wrong verdicts below
// ~1e-8); it is evaluated from the same exact solution written relative to the wall (the
// corrected, rescaled Appendix B, algebraically identical), accurate to rounding at any u+.
// No allocation on the common path (note stays empty); a few microseconds or less.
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

// Eq 11 (xi = 0): (u-, v-) of the next impact equal (u+, v+). The undamped orbit is the ellipse
// z = (cos tau - U sin tau, Y sin tau), U = u+ omega_bar, Y = v+ omega_bar, and |z|^2 = 1 again at
//   tau = atan2(2 U, U^2 + Y^2 - 1)  in (0, pi],
// with azimuth dtheta = atan2(Y sin tau, cos tau - U sin tau) (the chord's end).
FlightOutcome flight_undamped(double omega_bar, double u_plus, double v_plus);

// Appendix B corrected (typos 1-3 above). damped_frequency = false keeps the paper's frequency
// omegaB (an O(xi^2) error); true applies correction 5 and is exact (FlightMethod::appendix_b).
FlightOutcome flight_appendix_b(double xi, double omega_bar, double u_plus, double v_plus,
                                bool damped_frequency = true);

// Appendix B as printed: Z from the printed A, B and sqrt(B^2 - 4 A Y) (not evaluable when that
// discriminant is negative or A = 0), the printed eq 26 test with +2X sin and e^{xi (Z + 2 pi)};
// if it predicts an impact, tau_F is the smallest root of the printed eq 27 in (0, pi] (not
// evaluable when there is none), and (u-, v-) the printed eq 28 with the prefactor omega_bar/2.
// The printed appendix gives no azimuth: dtheta is NaN.
FlightOutcome flight_appendix_b_printed(double xi, double omega_bar, double u_plus, double v_plus);

// The printed eq 26 verdict alone: true = "another impact follows"; std::nullopt when Z cannot
// be evaluated.
std::optional<bool> appendix_b_printed_predicts_impact(double xi, double omega_bar, double u_plus,
                                                       double v_plus);

}  // namespace whirlbench
