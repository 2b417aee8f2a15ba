// The impact map (paper Section 3, Figs 5-6): impacts and flights iterated from (u0, v0) before
// the first impact, handing over to continuous contact (Section 4) when impacts accumulate.
//
// Conventions (core/conventions.hpp): u > 0 normal speed, v tangential velocity in the rolling
// direction, both / (r |omega|); scaled time tau = omegaB t. Impacts are instantaneous (the rigid
// limit of the contact): the impact law (eqs 7-10; the paper's Section 3 cites "eq 4" for it,
// meaning eqs 8-10) alternates with the flight law (eq 11 at xi = 0, the exact damped flight or
// Appendix B otherwise). The first impact happens at tau = 0, theta = 0.
//
// How a sequence ends:
//   - a flight that never returns: loss_of_contact;
//   - u+ < u_min: the impacts have accumulated (for eta > 0 and xi > 0 in finite time, a Zeno
//     sequence of hundreds of impacts); the motion is handed over to continuous contact with
//     Omega_bar_0 = v+ omega_bar and Section 4 (precession_evolution) decides between
//     rolling_precession and loss_of_contact;
//   - xi = 0, eta > 0: u decays geometrically, u_p = X^p u0 (eq 11 keeps u in flight), and v tends
//     to v_inf (undamped_limit_velocity). If |v_inf| omega_bar <= 1 the orbit only grazes the
//     wall (the flights tend to half periods, so the time grows without bound): grazing_orbit.
//     Otherwise the flights shorten geometrically, the accumulated time is finite, and Section 4
//     decides; at xi = 0 eqs 22/23 reach |Omega_bar| = 1 only asymptotically, which is reported
//     as grazing_orbit too;
//   - eta = 0 and xi = 0: u is constant, v reaches a fixed point (v = 1 after sticking if mu > 0,
//     Fig 5a; v0 itself if mu = 0): persistent_impacts as soon as an impact leaves v unchanged;
//   - a continuous contact that neither rolls nor is lost (mu = 0 and xi = 0: frictionless
//     sliding on the wall forever, the end of Fig 5b when |v| omega_bar > 1; or the unstable
//     equilibrium Omega_bar_0 = omega_bar_lim): undecided, with the reason;
//   - the printed Appendix B not evaluable: undecided, with the reason;
//   - max_impacts reached: undecided (e.g. eta = 0 with xi > 0 often settles on a periodic
//     impacting orbit that the iteration does not detect).
// Measured (test_impact_map, Fig 6 baseline, r/(R - r) = 5): hand-over after 650-1070 impacts
// at u_min = 1e-8; the whole sequence takes ~1.5 ms.
// The paper gives neither r/(R - r) nor the initial conditions of Fig 6; omega_bar is an input.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/outcome.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench {

struct ImpactRecord {
  double u_minus = 0.0, v_minus = 0.0;  // before the impact
  double u_plus = 0.0, v_plus = 0.0;    // after the impact
  double tau = 0.0;                     // scaled time of the impact (rigid: instantaneous)
  double theta = 0.0;                   // azimuth of the impact point (rad), unwrapped
  ImpactRegime regime = ImpactRegime::stick;
};

struct SequenceOptions {
  int max_impacts = 100000;  // a limit: reaching it gives Outcome::undecided
  double u_min = 1.0e-8;     // below this u the accumulation hands over to continuous contact
  int keep_first = 20;       // how many impacts to keep in SequenceResult::first
  FlightMethod flight = FlightMethod::exact;
};

struct SequenceResult {
  Outcome outcome = Outcome::undecided;
  bool contact_reached = false;       // the impacts accumulated into continuous contact
  int impacts = 0;                    // number of impacts computed
  double tau = 0.0;                   // time of the last impact (the hand-over's, if any)
  double theta = 0.0;                 // azimuth of the last impact (rad)
  double u = 0.0, v = 0.0;            // (u+, v+) after the last impact
  std::vector<ImpactRecord> first;    // the first keep_first impacts
  std::optional<double> Omega_bar_0;  // v+ omega_bar at the hand-over
  std::optional<PrecessionEvolution> precession;  // Section 4 from the hand-over (tau from it)
  std::optional<double> v_inf;                    // xi = 0, eta > 0: the closed-form limit of v
  double u_min = 0.0;                             // the option used, reported
  std::string reason;                             // how the outcome was decided
};

// Iterates eqs 7-10 and the flight map. Requires mu >= 0, eta, xi in [0, 1), omega_bar > 0,
// u0 > 0, v0 finite, max_impacts >= 1, u_min >= 0, keep_first >= 0.
SequenceResult impact_sequence(double mu, double eta, double xi, double omega_bar, double u0,
                               double v0, const SequenceOptions& options = {});

// xi = 0 closed-form limit: with Q = mu (1 + X) u0 / (1 - X) (the sum of the plateau half-widths
// q_p = mu (1 + X) X^p u0 of all impacts), v_inf = 1 if |1 - v0| <= Q, else v0 -/+ Q (towards 1).
// Requires mu >= 0, eta in (0, 1), u0 >= 0, v0 finite.
double undamped_limit_velocity(double mu, double eta, double u0, double v0);

// The outcome of a start at xi = 0 in closed form: when does a start (u0, v0) end in rolling
// precession under the rigid impact map? Derivation (eqs 7-11, 16, 20, 22-23 as corrected):
//   1. Flight (eq 11, xi = 0): the free orbit is an undamped isotropic oscillator, so the speed
//      and the angular momentum about the bore's centre are kept from wall to wall: u and v
//      before an impact equal u and v after the previous one, and every flight returns.
//   2. Impacts (eqs 7-10): u_p = X^p u0, and impact p moves v towards 1 by at most its plateau
//      half-width q_p = mu (1 + X) X^p u0, stopping at v = 1 (eq 9), where later impacts keep it.
//      The q_p add up to Q = mu (1 + X) u0 / (1 - X), so v_inf = 1 if |1 - v0| <= Q, else
//      v0 -/+ Q (undamped_limit_velocity). For eta = 0 (X = 1) u never decays: the impacts
//      persist (v reaches 1 after finitely many impacts if mu > 0) and contact is never reached.
//   3. Hand-over (Section 4, eq 16): the accumulated impacts become continuous contact with
//      Omega_bar_0 = v_inf omega_bar, which needs |Omega_bar_0| > 1; otherwise the flights tend to
//      half periods and the orbit only grazes the wall.
//   4. Precession (Section 4, Fig 7 as corrected): at xi = 0, eq 20 gives omega_bar_lim = 1.
//      Rolling is kept iff both omega_bar and Omega_bar_0 exceed omega_bar_lim: case (a)
//      Omega_bar_0 = omega_bar, case (b) Omega_bar_0 > omega_bar > 1 (eq 22 down to omega_bar),
//      case (c) 1 < Omega_bar_0 < omega_bar (eq 23 up to omega_bar). Every other start with
//      |Omega_bar_0| > 1 tends to |Omega_bar| = 1 only asymptotically (the fixed points of eqs 22
//      and 23 are +/-1 at xi = 0): grazing. Without friction (mu = 0) nothing changes v, and a
//      contact with |v0| omega_bar > 1 slides forever (undecided).
// Since 1/omega_bar < 1 <= v_inf whenever |1 - v0| <= Q or v0 > 1 + Q, steps 2-4 collapse to
//      rolling precession  <=>  mu > 0, eta > 0, omega_bar > 1 and v0 + Q > 1 / omega_bar,
// with Q = mu (1 + X(eta)) u0 / (1 - X(eta)) falling as eta rises (X falls from 1 to 0), so at
// xi = 0 the set of starts that end in rolling shrinks as eta rises, while the number of
// impacts before contact, ln(u_min / u0) / ln X, falls.
struct UndampedEvolution {
  Outcome outcome = Outcome::undecided;  // rolling_precession, grazing_orbit,
                                         // persistent_impacts (eta = 0) or undecided (mu = 0)
  double friction_sum = 0.0;             // Q = mu (1 + X) u0 / (1 - X); +inf for eta = 0
  double v_inf = 0.0;                    // the limit of v (v0 moved by Q towards 1; 1 if reached)
  double Omega_bar_0 = 0.0;              // v_inf omega_bar at the hand-over
  double margin = 0.0;                   // v0 + Q - 1 / omega_bar: rolling needs > 0 (and
                                         // omega_bar > 1, mu > 0, eta > 0)
  std::string reason;
};

// The closed form above. Requires mu >= 0, eta in [0, 1), omega_bar > 0, u0 > 0, v0 finite.
UndampedEvolution undamped_evolution(double mu, double eta, double omega_bar, double u0, double v0);

// Impacts that impact_sequence computes at xi = 0 before handing over to contact: the first
// n with X^n u0 < u_min, n = floor(ln(u_min / u0) / ln X) + 1 (1 if u0 X < u_min already).
// Requires eta in (0, 1), u0 > 0, u_min > 0.
long undamped_impacts_to_contact(double eta, double u0, double u_min);

}  // namespace whirlbench
