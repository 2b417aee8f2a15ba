// Continuous contact: precession (paper Section 4, eqs 14-24, corrected).
// Omega_bar = theta' (scaled orbital rate); contact needs Omega_bar > 1 (eq 16).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace whirlbench {

// Eq 20: omega_bar_lim = xi/mu + sqrt(1 + (xi/mu)^2). mu = 0 has no limit: std::nullopt.
std::optional<double> precession_limit(double mu, double xi);

// Eq 21: the dimensional limit on |omega| (rad/s) = omegaB (R - r) / r * omega_bar_lim.
std::optional<double> precession_limit_si(double mu, double xi, double bending_frequency,
                                          double bore_radius, double disk_radius);

// The rolling threshold at finite contact stiffness kappa, with the contact point on the disk's
// surface: the smallest omega_bar at which steady rolling (rho theta' = omega_bar, rho = 1 +
// static penetration) has a friction margin, 2 xi omega_bar <= mu N. Tends to eq 20 as O(1/kappa).
std::optional<double> rolling_threshold_finite_stiffness(double mu, double xi, double kappa);

// The static radius rho_bar = 1 + delta of steady contact with tangential speed v_t (scaled) at
// stiffness kappa: (1 + kappa) rho^2 - kappa rho - v_t^2 = 0. Requires |v_t| > 1.
double static_contact_radius(double tangential_speed, double kappa);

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

enum class PrecessionEnd { rolling, loss_of_contact, none };
std::string to_string(PrecessionEnd e);

// One interval on which a single closed form holds.
struct PrecessionPhase {
  std::string law;        // "eq22", "eq23", "eq24", "rolling", "exp_decay", "constant"
  double tau_begin = 0.0;
  double tau_end = 0.0;   // +inf for a phase that never ends
  double Omega_bar_begin = 0.0;
  double Omega_bar_end = 0.0;
};

struct PrecessionEvolution {
  PrecessionCase precession_case = PrecessionCase::no_contact;
  std::vector<PrecessionPhase> phases;
  PrecessionEnd end = PrecessionEnd::none;
  double tau_end = 0.0;  // time to rolling or to loss of contact (+inf when neither happens)
  double mu = 0.0, xi = 0.0, omega_bar = 0.0, Omega_bar_0 = 0.0;

  // Omega_bar at tau >= 0: omega_bar once rolling, std::nullopt after loss of contact.
  std::optional<double> Omega_bar_at(double tau) const;
};

// Omega_bar(tau) piecewise from the corrected eqs 22-24 (time enters as mu beta tau, and the
// friction sign follows the slip: + mu (Omega^2 - 1) below omega_bar, - above), every case.
PrecessionEvolution precession_evolution(double mu, double xi, double omega_bar,
                                         double Omega_bar_0);

}  // namespace whirlbench
