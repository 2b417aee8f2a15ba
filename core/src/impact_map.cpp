#include "whirlbench/core/impact_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "whirlbench/core/errors.hpp"

namespace whirlbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Continuous contact from the hand-over: Section 4 decides.
void hand_over(SequenceResult& r, double mu, double xi, double omega_bar, double v_plus) {
  const double W0 = v_plus * omega_bar;
  r.Omega_bar_0 = W0;
  if (xi == 0.0 && std::abs(W0) <= 1.0) {
    r.outcome = Outcome::grazing_orbit;
    r.reason = "xi = 0 and |v| omega_bar <= 1 as u -> 0: the orbit grazes the wall";
    return;
  }
  r.precession = precession_evolution(mu, xi, omega_bar, W0);
  const PrecessionEvolution& ev = *r.precession;
  if (ev.precession_case == PrecessionCase::no_contact) {
    r.outcome = Outcome::loss_of_contact;
    r.reason = "impacts accumulated with |Omega_bar_0| <= 1: no continuous contact";
    return;
  }
  r.contact_reached = true;
  switch (ev.end) {
    case PrecessionEnd::rolling:
      r.outcome = Outcome::rolling_precession;
      r.reason = "impacts accumulated into contact (" + to_string(ev.precession_case) +
                 "), which ends in rolling";
      return;
    case PrecessionEnd::loss_of_contact:
      r.outcome = Outcome::loss_of_contact;
      r.reason = "impacts accumulated into contact (" + to_string(ev.precession_case) +
                 "), which is lost at |Omega_bar| = 1";
      return;
    case PrecessionEnd::none:
      break;
  }
  if (xi == 0.0 && mu > 0.0) {
    r.outcome = Outcome::grazing_orbit;
    r.reason = "xi = 0: sliding contact tends to |Omega_bar| = 1 only asymptotically (grazing)";
  } else {
    r.outcome = Outcome::undecided;
    r.reason =
        "continuous contact that neither rolls nor is lost (" + to_string(ev.precession_case) + ")";
  }
}

}  // namespace

double undamped_limit_velocity(double mu, double eta, double u0, double v0) {
  require_in_range("mu", mu, 0.0, kInf, true, false);
  require_in_range("eta", eta, 0.0, 1.0, false, false);
  require_in_range("u0", u0, 0.0, kInf, true, false);
  require_finite("v0", v0);
  const double X = restitution_coefficient(eta);
  const double Q = mu * (1.0 + X) * u0 / (1.0 - X);  // sum over p of mu (1 + X) X^p u0
  if (std::abs(1.0 - v0) <= Q) return 1.0;
  return v0 < 1.0 ? v0 + Q : v0 - Q;
}

UndampedEvolution undamped_evolution(double mu, double eta, double omega_bar, double u0,
                                     double v0) {
  // The derivation is in impact_map.hpp (eqs 7-11 for the impacts and flights, eq 16 for the
  // contact, eq 20 and Fig 7 as corrected for the stability of the precession).
  require_in_range("mu", mu, 0.0, kInf, true, false);
  require_in_range("eta", eta, 0.0, 1.0, true, false);
  require_positive("omega_bar", omega_bar);
  require_positive("u0", u0);
  require_finite("v0", v0);
  UndampedEvolution r;
  if (eta == 0.0) {
    // X = 1 (eq 7): u is kept by every impact and every flight (eq 11); the impacts never end.
    r.outcome = Outcome::persistent_impacts;
    r.friction_sum = mu > 0.0 ? kInf : 0.0;
    r.v_inf = mu > 0.0 ? 1.0 : v0;
    r.Omega_bar_0 = r.v_inf * omega_bar;
    r.margin = r.friction_sum + v0 - 1.0 / omega_bar;
    r.reason = "eta = 0: u never decays, the impacts never accumulate into contact";
    return r;
  }
  const double X = restitution_coefficient(eta);     // eq 7
  r.friction_sum = mu * (1.0 + X) * u0 / (1.0 - X);  // sum of eqs 8-10's q_p over p
  r.v_inf = undamped_limit_velocity(mu, eta, u0, v0);
  r.Omega_bar_0 = r.v_inf * omega_bar;  // Section 4's start
  r.margin = v0 + r.friction_sum - 1.0 / omega_bar;
  if (!(std::abs(r.Omega_bar_0) > 1.0)) {  // eq 16: N = Omega_bar_0^2 - 1 <= 0
    r.outcome = Outcome::grazing_orbit;
    r.reason = "|v_inf| omega_bar <= 1: no continuous contact, the orbit grazes the wall";
    return r;
  }
  if (mu == 0.0) {
    r.outcome = Outcome::undecided;
    r.reason = "mu = 0, xi = 0: frictionless sliding on the wall forever";
    return r;
  }
  // Eq 20 at xi = 0: omega_bar_lim = 1; Fig 7 (corrected): rolling iff omega_bar and
  // Omega_bar_0 both exceed it.
  if (omega_bar > 1.0 && r.Omega_bar_0 > 1.0) {
    r.outcome = Outcome::rolling_precession;
    r.reason = "v0 + Q > 1 / omega_bar and omega_bar > 1: contact, then rolling";
  } else {
    r.outcome = Outcome::grazing_orbit;
    r.reason = "contact tends to |Omega_bar| = 1 only asymptotically (xi = 0): grazing";
  }
  return r;
}

long undamped_impacts_to_contact(double eta, double u0, double u_min) {
  require_in_range("eta", eta, 0.0, 1.0, false, false);
  require_positive("u0", u0);
  require_positive("u_min", u_min);
  const double X = restitution_coefficient(eta);
  // u+ of impact n (1-based) is X^n u0 (eqs 7 and 11); the first n with X^n u0 < u_min.
  const double n = std::floor(std::log(u_min / u0) / std::log(X)) + 1.0;
  return std::max(1L, static_cast<long>(n));
}

SequenceResult impact_sequence(double mu, double eta, double xi, double omega_bar, double u0,
                               double v0, const SequenceOptions& options) {
  require_in_range("mu", mu, 0.0, kInf, true, false);
  require_in_range("eta", eta, 0.0, 1.0, true, false);
  require_in_range("xi", xi, 0.0, 1.0, true, false);
  require_positive("omega_bar", omega_bar);
  require_positive("u0", u0);
  require_finite("v0", v0);
  if (options.max_impacts < 1) {
    throw InvalidParameter("max_impacts", static_cast<double>(options.max_impacts), "[1, inf)");
  }
  require_in_range("u_min", options.u_min, 0.0, kInf, true, false);
  if (options.keep_first < 0) {
    throw InvalidParameter("keep_first", static_cast<double>(options.keep_first), "[0, inf)");
  }

  SequenceResult r;
  r.u_min = options.u_min;
  if (xi == 0.0 && eta > 0.0) r.v_inf = undamped_limit_velocity(mu, eta, u0, v0);
  const double X = restitution_coefficient(eta);
  r.first.reserve(static_cast<std::size_t>(std::min(options.keep_first, options.max_impacts)));

  double u = u0, v = v0, tau = 0.0, theta = 0.0;
  for (int p = 0; p < options.max_impacts; ++p) {
    const ImpactOutcome imp = apply_impact_law_with_restitution(mu, X, u, v);  // eqs 7-10
    if (p < options.keep_first) {
      r.first.push_back(ImpactRecord{u, v, imp.u_plus, imp.v_plus, tau, theta, imp.regime});
    }
    r.impacts = p + 1;
    r.tau = tau;
    r.theta = theta;
    r.u = imp.u_plus;
    r.v = imp.v_plus;

    if (imp.u_plus < options.u_min) {
      hand_over(r, mu, xi, omega_bar, imp.v_plus);
      return r;
    }
    if (eta == 0.0 && xi == 0.0 && imp.v_plus == v) {
      // u is constant (X = 1, eq 11) and v is at a fixed point of the impact law.
      r.outcome = Outcome::persistent_impacts;
      r.reason = "eta = 0, xi = 0: u constant and v at a fixed point of the impact law";
      return r;
    }
    const FlightOutcome f = flight_map(xi, omega_bar, imp.u_plus, imp.v_plus, options.flight);
    if (!f.evaluable) {
      r.outcome = Outcome::undecided;
      r.reason = "flight law not evaluable: " + f.note;
      return r;
    }
    if (!f.impact) {
      r.outcome = Outcome::loss_of_contact;
      r.reason = "the flight after the last impact never returns";
      return r;
    }
    tau += f.tau;
    theta += f.dtheta;
    u = f.u_minus;
    v = f.v_minus;
  }
  r.outcome = Outcome::undecided;
  r.reason = "max_impacts reached";
  return r;
}

}  // namespace whirlbench
