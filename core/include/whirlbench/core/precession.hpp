// Continuous contact: precession (paper Section 4, eqs 14-24, corrected).
//
// Conventions (core/conventions.hpp): scaled time tau = omegaB t; Omega_bar = theta' is the
// scaled orbital rate, positive in the rolling direction (forward whirl); omega_bar =
// r |omega| / ((R - r) omegaB) > 0 is the scaled spin; forces are scaled by M omegaB^2 (R - r)
// (the paper prints K (R - r), but eq 16 only holds with M omegaB^2 (R - r)). In the rigid limit
// the disk centre stays at rho = R - r, so the slip of the contact point is Omega_bar - omega_bar
// and rolling is Omega_bar = omega_bar.
//
// The model on the wall (eqs 14-19, corrected):
//   eq 16:  N = -F_rho = Omega_bar^2 - 1; contact needs N > 0, i.e. |Omega_bar| > 1;
//   eq 17:  dOmega_bar/dtau = F_theta - 2 xi Omega_bar (the paper's eq 15 prints Omega where it
//           means dOmega/dt, with theta' = Omega and rho' = rho'' = 0);
//   sliding (eq 19, completed): F_theta = +mu N when Omega_bar < omega_bar (the wall drives the
//           orbit forward) and -mu N when Omega_bar > omega_bar (the paper omits this branch);
//   rolling (eq 18, corrected to |F_theta| <= mu N): Omega_bar = omega_bar, held while
//           2 xi omega_bar <= mu (omega_bar^2 - 1), i.e. omega_bar >= omega_bar_lim (eq 20).
// With alpha = xi / mu, beta = sqrt(1 + alpha^2) and omega_bar_lim = alpha + beta, the sliding
// solutions are (eqs 22-24 corrected: time enters as mu beta tau; the printed beta tau is right
// only at mu = 1):
//   eq 22 (Omega_bar > omega_bar):  Omega_bar = beta coth(acoth((Omega_bar_0 + alpha)/beta)
//                                              + mu beta tau) - alpha
//   eq 23 (below omega_bar, |Omega_bar - alpha| > beta):
//                                   Omega_bar = beta coth(acoth((Omega_bar_0 - alpha)/beta)
//                                              - mu beta tau) + alpha
//   eq 24 (below omega_bar, |Omega_bar - alpha| < beta):
//                                   Omega_bar = beta tanh(atanh((Omega_bar_0 - alpha)/beta)
//                                              - mu beta tau) + alpha
// The code evaluates them in a form that stays accurate for small mu (alpha, beta large), using
// alpha + beta = omega_bar_lim, beta - alpha = 1 / omega_bar_lim and mu beta = hypot(mu, xi).
//
// Known errors of the paper's Section 4 corrected here:
//   - case (b) "decreases until it reaches omega_bar" holds only for omega_bar > 1; for
//     omega_bar <= 1 contact is lost at Omega_bar = 1 first, so case (b) cannot end in rolling;
//   - case (b) with 1 < omega_bar < omega_bar_lim passes omega_bar and follows eq 24 to loss;
//   - the case Omega_bar_0 < omega_bar <= omega_bar_lim also follows eq 24 to loss (Fig 7);
//   - with xi = 0 the fixed points of eqs 22 and 23 are Omega_bar = +1 and -1 themselves, so a
//     trajectory heading there approaches grazing contact only asymptotically (no finite loss).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace whirlbench {

// Eq 20: omega_bar_lim = xi/mu + sqrt(1 + (xi/mu)^2). mu = 0 has no limit: std::nullopt (no
// spin rate can hold rolling precession without friction when xi > 0).
// Requires mu >= 0, 0 <= xi < 1.
std::optional<double> precession_limit(double mu, double xi);

// Eq 21: the dimensional limit on |omega| (rad/s) = omegaB (R - r) / r * omega_bar_lim.
// bending_frequency omegaB in rad/s, bore_radius R and disk_radius r in m, R > r > 0.
std::optional<double> precession_limit_si(double mu, double xi, double bending_frequency,
                                          double bore_radius, double disk_radius);

// Scaled static penetration delta = rho_bar - 1 of steady contact with tangential speed
// v_t = rho_bar theta' (scaled) at stiffness kappa: the radial balance
// rho theta'^2 = rho + kappa (rho - 1) gives (1 + kappa) rho^2 - kappa rho - v_t^2 = 0, solved in a
// cancellation-free form. The scaled normal force is then N = kappa delta = v_t^2/rho - rho.
// Requires |v_t| >= 1 (delta = 0 at |v_t| = 1) and kappa > 0.
double static_penetration(double tangential_speed, double kappa);

// The static radius rho_bar = 1 + static_penetration(v_t, kappa).
double static_contact_radius(double tangential_speed, double kappa);

// The rolling threshold at finite contact stiffness kappa, with the contact point on the disk's
// surface: the smallest omega_bar at which steady rolling (rho theta' = omega_bar at the static
// radius) has a friction margin, 2 xi omega_bar <= mu N(omega_bar). N/omega_bar increases
// strictly with omega_bar, so the root is unique; it is found by bracketed root finding (TOMS 748).
// It tends to eq 20 as kappa -> inf with an O(1/kappa) shift,
//   omega_bar_th - omega_bar_lim ~ alpha L (L^2 + 1) / (beta kappa),  L = omega_bar_lim.
// std::nullopt when mu = 0, or when no spin suffices: N/omega_bar tends to
// kappa / sqrt(1 + kappa), so none exists unless mu kappa / sqrt(1 + kappa) > 2 xi.
// Returns 1 when xi = 0 and mu > 0 (every omega_bar > 1 rolls).
std::optional<double> rolling_threshold_finite_stiffness(double mu, double xi, double kappa);

enum class PrecessionCase {
  a_rolling,            // Omega_bar_0 = omega_bar >= omega_bar_lim: rolling precession holds
  a_rolling_unstable,   // Omega_bar_0 = omega_bar < omega_bar_lim: slips, then eq 24 to loss
  b_above_spin,         // Omega_bar_0 > omega_bar: eq 22 down to omega_bar (or to 1 first)
  c_rising_to_rolling,  // omega_bar_lim < Omega_bar_0 < omega_bar: eq 23 up to rolling
  d_falling_to_loss,    // 1 < Omega_bar_0 < omega_bar, Omega_bar_0 < omega_bar_lim: eq 24 to 1
  equilibrium,          // Omega_bar_0 = omega_bar_lim < omega_bar: the unstable fixed point
  backward_whirl,       // Omega_bar_0 < -1: friction decelerates the orbit (eq 23 form) to loss
  frictionless,         // mu = 0: Omega_bar = Omega_bar_0 exp(-2 xi tau)
  no_contact,           // |Omega_bar_0| <= 1: the centrifugal force cannot hold contact
};
std::string to_string(PrecessionCase c);

// How the evolution ends: rolling (at tau_end), loss of contact (|Omega_bar| reaches 1 at
// tau_end), or none (tau_end = +inf: the equilibrium, frictionless sliding with xi = 0, and the
// xi = 0 approaches to |Omega_bar| = 1, which take infinite time).
enum class PrecessionEnd { rolling, loss_of_contact, none };
std::string to_string(PrecessionEnd e);

// One interval on which a single closed form holds.
struct PrecessionPhase {
  std::string law;  // "eq22", "eq23", "eq24", "rolling", "exp_decay", "constant"
  double tau_begin = 0.0;
  double tau_end = 0.0;  // +inf for a phase that never ends
  double Omega_bar_begin = 0.0;
  double Omega_bar_end = 0.0;  // the limit when tau_end = +inf
};

struct PrecessionEvolution {
  PrecessionCase precession_case = PrecessionCase::no_contact;
  std::vector<PrecessionPhase> phases{};
  PrecessionEnd end = PrecessionEnd::none;
  double tau_end = 0.0;  // time to rolling or to loss of contact (+inf when neither happens)
  double mu = 0.0, xi = 0.0, omega_bar = 0.0, Omega_bar_0 = 0.0;

  // Omega_bar at tau >= 0: omega_bar once rolling, std::nullopt after loss of contact (a tau
  // equal to the loss time still gives |Omega_bar| = 1). Throws InvalidParameter for tau < 0.
  std::optional<double> Omega_bar_at(double tau) const;
};

// Omega_bar(tau) piecewise from the corrected eqs 22-24 (time enters as mu beta tau, and the
// friction sign follows the slip: + mu (Omega^2 - 1) below omega_bar, - above), every case, with
// the times of the phase changes found by inverting the closed forms. Exact comparisons decide
// the edge cases: Omega_bar_0 == omega_bar is case (a), Omega_bar_0 == omega_bar_lim is the
// equilibrium, omega_bar == omega_bar_lim rolls (zero margin). Requires mu >= 0, 0 <= xi < 1,
// omega_bar > 0, Omega_bar_0 finite.
PrecessionEvolution precession_evolution(double mu, double xi, double omega_bar,
                                         double Omega_bar_0);

// The printed eqs 22-24 (beta tau instead of mu beta tau), for tests that show the error.
// law: 22, 23 or 24. Evaluated literally with the coth/tanh forms; NaN where undefined.
double precession_rate_printed(int law, double mu, double xi, double Omega_bar_0, double tau);

}  // namespace whirlbench
