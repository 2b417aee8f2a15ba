#include "whirlbench/core/precession.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "whirlbench/core/errors.hpp"

namespace whirlbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void require_mu_xi(double mu, double xi) {
  require_in_range("mu", mu, 0.0, kInf, true, false);
  require_in_range("xi", xi, 0.0, 1.0, true, false);
}

// The constants of the sliding solutions for mu > 0, in a form accurate for small mu:
// L = alpha + beta = omega_bar_lim, iL = beta - alpha = 1/L, mb = mu beta = hypot(mu, xi).
struct Sliding {
  double L, iL, mb;
  Sliding(double mu, double xi) {
    mb = std::hypot(mu, xi);
    L = (xi + mb) / mu;
    iL = mu / (xi + mb);
  }
  // Each law written as Omega_bar = inverse(F(Omega_bar_0) +/- mb tau).
  // eq 22: F = acoth((Omega + alpha)/beta) = 1/2 ln((Omega + L)/(Omega - 1/L)), Omega > 1/L;
  //        F(tau) = F0 + mb tau.
  double F22(double W) const { return 0.5 * std::log((W + L) / (W - iL)); }
  double inv22(double A) const {
    const double e = std::exp(-2.0 * A);  // A > 0
    return (L * e + iL) / (-std::expm1(-2.0 * A));
  }
  // eq 23: F = acoth((Omega - alpha)/beta) = 1/2 ln((Omega + 1/L)/(Omega - L)), for Omega > L
  //        (F > 0) or Omega < -1/L (F < 0); F(tau) = F0 - mb tau.
  double F23(double W) const { return 0.5 * std::log((W + iL) / (W - L)); }
  double inv23(double B) const {
    if (B > 0.0) {
      const double e = std::exp(-2.0 * B);
      return (L + iL * e) / (-std::expm1(-2.0 * B));
    }
    const double e = std::exp(2.0 * B);
    return (e * L + iL) / std::expm1(2.0 * B);
  }
  // eq 24: F = atanh((Omega - alpha)/beta) = 1/2 ln((Omega + 1/L)/(L - Omega)), -1/L < Omega < L;
  //        F(tau) = F0 - mb tau.
  double F24(double W) const { return 0.5 * std::log((W + iL) / (L - W)); }
  double inv24(double D) const {
    if (D > 0.0) {
      const double e = std::exp(-2.0 * D);
      return (L - iL * e) / (1.0 + e);
    }
    const double e = std::exp(2.0 * D);
    return (e * L - iL) / (1.0 + e);
  }
  // Times from W0 to W1 along each law (+inf when W1 is the law's asymptote).
  double time22(double W0, double W1) const { return (F22(W1) - F22(W0)) / mb; }
  double time23(double W0, double W1) const { return (F23(W0) - F23(W1)) / mb; }
  double time24(double W0, double W1) const { return (F24(W0) - F24(W1)) / mb; }
};

double evaluate_phase(const PrecessionPhase& p, double mu, double xi, double omega_bar,
                      double tau) {
  const double dt = tau - p.tau_begin;
  if (p.law == "rolling") return omega_bar;
  if (p.law == "constant") return p.Omega_bar_begin;
  if (p.law == "exp_decay") return p.Omega_bar_begin * std::exp(-2.0 * xi * dt);
  const Sliding s(mu, xi);
  if (p.law == "eq22") return s.inv22(s.F22(p.Omega_bar_begin) + s.mb * dt);
  if (p.law == "eq23") return s.inv23(s.F23(p.Omega_bar_begin) - s.mb * dt);
  return s.inv24(s.F24(p.Omega_bar_begin) - s.mb * dt);  // "eq24"
}

PrecessionPhase phase(const char* law, double t0, double t1, double W0, double W1) {
  return PrecessionPhase{law, t0, t1, W0, W1};
}

}  // namespace

std::optional<double> precession_limit(double mu, double xi) {
  require_mu_xi(mu, xi);
  if (mu == 0.0) return std::nullopt;
  // Eq 20: xi/mu + sqrt(1 + (xi/mu)^2), written as (xi + hypot(mu, xi)) / mu.
  return (xi + std::hypot(mu, xi)) / mu;
}

std::optional<double> precession_limit_si(double mu, double xi, double bending_frequency,
                                          double bore_radius, double disk_radius) {
  require_positive("bending_frequency", bending_frequency);
  require_positive("disk_radius", disk_radius);
  require_positive("bore_radius", bore_radius);
  if (!(bore_radius > disk_radius)) {
    throw InvalidParameter("bore_radius", bore_radius,
                           "(disk_radius, inf), disk_radius = " + std::to_string(disk_radius));
  }
  const auto lim = precession_limit(mu, xi);
  if (!lim) return std::nullopt;
  // Eq 21: |omega| > omegaB (R - r) / r [xi/mu + sqrt(1 + (xi/mu)^2)].
  return bending_frequency * (bore_radius - disk_radius) / disk_radius * *lim;
}

double static_penetration(double tangential_speed, double kappa) {
  require_finite("tangential_speed", tangential_speed);
  require_positive("kappa", kappa);
  const double a = tangential_speed * tangential_speed - 1.0;
  if (a < 0.0) {
    throw InvalidParameter("tangential_speed", tangential_speed,
                           "|v_t| >= 1 (no steady contact below the natural orbit rate)");
  }
  // (1 + kappa)(1 + delta)^2 - kappa (1 + delta) - v^2 = 0 expands to
  // (1 + kappa) delta^2 + (2 + kappa) delta - (v^2 - 1) = 0; the positive root without
  // cancellation:
  const double b = 2.0 + kappa;
  return 2.0 * a / (b + std::sqrt(b * b + 4.0 * (1.0 + kappa) * a));
}

double static_contact_radius(double tangential_speed, double kappa) {
  return 1.0 + static_penetration(tangential_speed, kappa);
}

std::optional<double> rolling_threshold_finite_stiffness(double mu, double xi, double kappa) {
  require_mu_xi(mu, xi);
  require_positive("kappa", kappa);
  if (mu == 0.0) return std::nullopt;
  if (xi == 0.0) return 1.0;
  // h(w) = N(w)/w - 2 xi/mu, N = kappa delta at rolling speed w; strictly increasing in w,
  // tending to kappa/sqrt(1 + kappa) - 2 xi/mu.
  const double need = 2.0 * xi / mu;
  if (!(kappa / std::sqrt(1.0 + kappa) > need)) return std::nullopt;
  auto h = [&](double w) { return kappa * static_penetration(w, kappa) / w - need; };
  // N <= w^2 - 1 (rho >= 1), so h < 0 below the rigid limit: bracket from there upward.
  double lo = *precession_limit(mu, xi);
  double hi = 2.0 * lo;
  double hlo = h(lo);
  if (hlo >= 0.0) return lo;  // only when rounding makes the rigid limit itself sufficient
  double hhi = h(hi);
  while (hhi < 0.0) {
    lo = hi;
    hlo = hhi;
    hi *= 2.0;
    hhi = h(hi);
    if (!std::isfinite(hi)) return std::nullopt;
  }
  std::uintmax_t iterations = 200;
  const auto r = boost::math::tools::toms748_solve(
      h, lo, hi, hlo, hhi, boost::math::tools::eps_tolerance<double>(52), iterations);
  return 0.5 * (r.first + r.second);
}

std::string to_string(PrecessionCase c) {
  switch (c) {
    case PrecessionCase::a_rolling:
      return "a_rolling";
    case PrecessionCase::a_rolling_unstable:
      return "a_rolling_unstable";
    case PrecessionCase::b_above_spin:
      return "b_above_spin";
    case PrecessionCase::c_rising_to_rolling:
      return "c_rising_to_rolling";
    case PrecessionCase::d_falling_to_loss:
      return "d_falling_to_loss";
    case PrecessionCase::equilibrium:
      return "equilibrium";
    case PrecessionCase::backward_whirl:
      return "backward_whirl";
    case PrecessionCase::frictionless:
      return "frictionless";
    case PrecessionCase::no_contact:
      return "no_contact";
  }
  return "no_contact";
}

std::string to_string(PrecessionEnd e) {
  switch (e) {
    case PrecessionEnd::rolling:
      return "rolling";
    case PrecessionEnd::loss_of_contact:
      return "loss_of_contact";
    case PrecessionEnd::none:
      return "none";
  }
  return "none";
}

PrecessionEvolution precession_evolution(double mu, double xi, double omega_bar,
                                         double Omega_bar_0) {
  require_mu_xi(mu, xi);
  require_positive("omega_bar", omega_bar);
  require_finite("Omega_bar_0", Omega_bar_0);

  PrecessionEvolution ev{.mu = mu, .xi = xi, .omega_bar = omega_bar, .Omega_bar_0 = Omega_bar_0};
  const double W0 = Omega_bar_0;

  auto finish = [&ev](PrecessionEnd end, double tau_end) {
    ev.end = end;
    ev.tau_end = tau_end;
  };
  // Ends a phase that heads for |Omega_bar| = 1: a finite time is a loss of contact; an infinite
  // one (xi = 0, where +/-1 are the fixed points) never ends.
  auto finish_at_wall = [&](double t) {
    if (std::isfinite(t)) {
      finish(PrecessionEnd::loss_of_contact, t);
    } else {
      finish(PrecessionEnd::none, kInf);
    }
  };

  // Eq 16: contact needs N = Omega_bar^2 - 1 > 0.
  if (!(std::abs(W0) > 1.0)) {
    ev.precession_case = PrecessionCase::no_contact;
    finish(PrecessionEnd::loss_of_contact, 0.0);
    return ev;
  }

  if (mu == 0.0) {
    // Eq 17 with F_theta = 0: Omega_bar = Omega_bar_0 exp(-2 xi tau), contact lost at |.| = 1.
    ev.precession_case = PrecessionCase::frictionless;
    if (xi == 0.0) {
      ev.phases.push_back(phase("constant", 0.0, kInf, W0, W0));
      finish(PrecessionEnd::none, kInf);
    } else {
      const double t = std::log(std::abs(W0)) / (2.0 * xi);
      ev.phases.push_back(phase("exp_decay", 0.0, t, W0, std::copysign(1.0, W0)));
      finish(PrecessionEnd::loss_of_contact, t);
    }
    return ev;
  }

  const Sliding s(mu, xi);
  const double L = s.L;               // omega_bar_lim (eq 20)
  const bool rolls = omega_bar >= L;  // rolling margin 2 xi omega_bar <= mu (omega_bar^2 - 1)

  // Continues below omega_bar by eq 24 from Omega_bar = w (1 < w < L) to loss at 1.
  auto eq24_to_loss = [&](double t0, double w) {
    const double t1 = t0 + s.time24(w, 1.0);
    ev.phases.push_back(phase("eq24", t0, t1, w, 1.0));
    finish(PrecessionEnd::loss_of_contact, t1);
  };

  if (W0 < -1.0) {
    // Backward whirl: the slip Omega - omega_bar < 0, so F_theta = +mu N; Omega - alpha < -beta:
    // the eq 23 form, with Omega rising towards its fixed point alpha - beta = -1/L. Since
    // -1/L > -1 for xi > 0, contact is lost at Omega = -1 in finite time (xi = 0: -1/L = -1,
    // reached only asymptotically).
    ev.precession_case = PrecessionCase::backward_whirl;
    const double t = s.time23(W0, -1.0);
    ev.phases.push_back(phase("eq23", 0.0, t, W0, -1.0));
    finish_at_wall(t);
    return ev;
  }

  if (W0 == omega_bar) {  // case (a)
    if (rolls) {
      ev.precession_case = PrecessionCase::a_rolling;
      ev.phases.push_back(phase("rolling", 0.0, kInf, W0, W0));
      finish(PrecessionEnd::rolling, 0.0);
    } else {
      ev.precession_case = PrecessionCase::a_rolling_unstable;
      eq24_to_loss(0.0, W0);
    }
    return ev;
  }

  if (W0 > omega_bar) {  // case (b): eq 22 decreasing
    ev.precession_case = PrecessionCase::b_above_spin;
    if (omega_bar <= 1.0) {
      // Contact is lost at Omega_bar = 1 before omega_bar is reached (paper error: the text says
      // it decreases until it reaches omega_bar). For xi = 0 the fixed point of eq 22 is 1
      // itself: an infinite time.
      const double t = s.time22(W0, 1.0);
      ev.phases.push_back(phase("eq22", 0.0, t, W0, 1.0));
      finish_at_wall(t);
      return ev;
    }
    const double t1 = s.time22(W0, omega_bar);
    ev.phases.push_back(phase("eq22", 0.0, t1, W0, omega_bar));
    if (rolls) {
      ev.phases.push_back(phase("rolling", t1, kInf, omega_bar, omega_bar));
      finish(PrecessionEnd::rolling, t1);
    } else {
      eq24_to_loss(t1, omega_bar);  // 1 < omega_bar < omega_bar_lim: no friction margin
    }
    return ev;
  }

  // 1 < W0 < omega_bar: friction drives the orbit forward.
  if (W0 > L) {  // case (c): eq 23 increasing to rolling
    ev.precession_case = PrecessionCase::c_rising_to_rolling;
    const double t1 = s.time23(W0, omega_bar);
    ev.phases.push_back(phase("eq23", 0.0, t1, W0, omega_bar));
    ev.phases.push_back(phase("rolling", t1, kInf, omega_bar, omega_bar));
    finish(PrecessionEnd::rolling, t1);
  } else if (W0 == L) {
    ev.precession_case = PrecessionCase::equilibrium;
    ev.phases.push_back(phase("constant", 0.0, kInf, W0, W0));
    finish(PrecessionEnd::none, kInf);
  } else {  // case (d): eq 24 decreasing to loss
    ev.precession_case = PrecessionCase::d_falling_to_loss;
    eq24_to_loss(0.0, W0);
  }
  return ev;
}

std::optional<double> PrecessionEvolution::Omega_bar_at(double tau) const {
  require_in_range("tau", tau, 0.0, kInf, true, true);
  for (const auto& p : phases) {
    if (tau <= p.tau_end) return evaluate_phase(p, mu, xi, omega_bar, tau);
  }
  if (end == PrecessionEnd::rolling) return omega_bar;
  return std::nullopt;
}

double precession_rate_printed(int law, double mu, double xi, double Omega_bar_0, double tau) {
  const double alpha = xi / mu;
  const double beta = std::sqrt(1.0 + alpha * alpha);
  auto acoth = [](double x) { return 0.5 * std::log((x + 1.0) / (x - 1.0)); };
  auto coth = [](double x) { return 1.0 / std::tanh(x); };
  switch (law) {
    case 22:  // printed eq 22
      return beta * coth(acoth((Omega_bar_0 + alpha) / beta) + beta * tau) - alpha;
    case 23:  // printed eq 23
      return beta * coth(acoth((Omega_bar_0 - alpha) / beta) - beta * tau) + alpha;
    case 24:  // printed eq 24
      return beta * std::tanh(std::atanh((Omega_bar_0 - alpha) / beta) - beta * tau) + alpha;
    default:
      throw InvalidParameter("law", static_cast<double>(law), "22, 23 or 24");
  }
}

}  // namespace whirlbench
