// Sticking in the full model: the choice at zero slip (eq 5: stick while the needed friction is
// inside the cone) and the decision of rolling precession (a stick that is certain to last).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "model.hpp"

namespace whirlbench {

namespace full_model_detail {

// Whether sticking is certain to last for ever (Lyapunov certificate of the stick phase).
// While sticking (eq 5, v_t = omega_bar = w) the radial motion is a damped one-degree oscillator
//   rho'' = w^2 / rho - rho - kappa (rho - 1) - c rho',   c = 2 xi + 2 eta sqrt(kappa),
// with energy E = rho'^2 / 2 + V(rho), V = rho^2 / 2 - w^2 ln rho + kappa (rho - 1)^2 / 2, and
// dE/dtau = -c rho'^2 <= 0: the set {E <= E(now)} is never left while the contact stays pressed
// and the needed friction F* = w (2 xi + rho' / rho) stays in the cone. V is convex
// (V'' = 1 + kappa + w^2 / rho^2 >= 1 + kappa), so on that set, with D = E - V(rho_eq),
//   |rho - rho_eq| <= sqrt(2 D / (1 + kappa)),   |rho'| <= sqrt(2 D),
// rho_eq the root > 1 of (1 + kappa) rho^2 - kappa rho - w^2 = 0 (the static penetration of
// rolling). If N = kappa (rho - 1) + 2 eta sqrt(kappa) rho' > 0 and mu N - |F*| > 0 hold over the
// whole box, no stick-to-slip or exit event can ever occur: the disk rolls for ever and converges
// to steady rolling precession (Section 4). Returns the friction margin guaranteed over the box
// (> 0: certified), or a value <= 0.
namespace {

// The friction margin guaranteed over the box of energy excess D (the certificate's last part).
// Every operation is monotone in D (rounded sums, products, quotients and square roots of
// monotone terms are monotone), so in floating point too a smaller D never gives a smaller
// margin.
double margin_for_excess(const ContactRhs& r, double rho_eq, double D) {
  const double k = r.kappa, w = r.omega_bar;
  const double rho_span = std::sqrt(2.0 * D / (1.0 + k)), speed_span = std::sqrt(2.0 * D);
  const double rho_low = rho_eq - rho_span;
  if (rho_low <= 1.0) return -1.0;
  const double N_min = k * (rho_low - 1.0) - r.damping * speed_span;
  const double F_max = w * (2.0 * r.xi + speed_span / rho_low);
  if (N_min <= 0.0) return -1.0;
  return r.mu * N_min - F_max;
}

}  // namespace

RollingCertificate rolling_certificate(const ContactRhs& r) {
  RollingCertificate c;
  const double w = r.omega_bar, k = r.kappa;
  c.rho_eq = (k + std::sqrt(k * k + 4.0 * (1.0 + k) * w * w)) / (2.0 * (1.0 + k));
  if (!(c.rho_eq > 1.0) || !(margin_for_excess(r, c.rho_eq, 0.0) > 0.0)) return c;
  c.possible = true;
  // An excess with margin <= 0: there rho_span = 2 (rho_eq - 1), so rho_low < 1. Bisection then
  // brings it down to the threshold (the margin is monotone in D, to the last bit).
  double lo = 0.0, hi = 2.0 * (1.0 + k) * (c.rho_eq - 1.0) * (c.rho_eq - 1.0);
  if (margin_for_excess(r, c.rho_eq, hi) > 0.0) {  // (not expected: then never skip)
    c.excess_limit = std::numeric_limits<double>::infinity();
    return c;
  }
  for (int i = 0; i < kCertificateBisections && lo < hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (margin_for_excess(r, c.rho_eq, mid) > 0.0 ? lo : hi) = mid;
  }
  c.excess_limit = hi;
  return c;
}

double certain_rolling_margin(const ContactRhs& r, const RollingCertificate& c, const Vec& y,
                              double rtol, double atol) {
  if (!c.possible) return -1.0;  // not even the equilibrium itself has a margin
  const double w = r.omega_bar, k = r.kappa;
  const double rho = 1.0 + y[0];
  const double rho_eq = c.rho_eq;
  const double dr = rho - rho_eq;  // exact (Sterbenz: rho and rho_eq are within a factor 2)
  // First a cheap lower bound on D, without the logarithm, a quotient or the slack: V'' >=
  // 1 + kappa gives V(rho) - V(rho_eq) >= (1 + kappa) dr^2 / 2 - |V'(rho_eq)| |dr|, and the
  // rounding of dV below is under 8 ulps of its terms (log1p within 2 ulps; |log1p(x)| <= 2 |x|
  // for |x| <= 1/2); bound_error takes four times both. If that bound already reaches the excess
  // whose margin is <= 0, so does the full D's (the margin only falls as D grows): most steps of
  // a stick phase that is not yet certain stop here. The result is the same as without this test.
  if (std::abs(dr) <= 0.5 * rho_eq) {
    const double t1 = std::abs(dr) * (rho + rho_eq) / 2.0;
    const double t2 = 2.0 * w * w * std::abs(dr);  // >= 2 w^2 |dr| / rho_eq: rho_eq > 1
    const double t3 = k * std::abs(dr) * std::abs(rho + rho_eq - 2.0) / 2.0;
    const double residual = 8.0 * kEps * (1.0 + k + w * w) * rho_eq * std::abs(dr);
    const double bound_error = 4.0 * (residual + 8.0 * kEps * (t1 + t2 + t3));
    const double x_low =
        kCertificateEnergyFactor *
        std::max(0.0, (y[1] * y[1] / 2.0 + (1.0 + k) * dr * dr / 2.0 - bound_error) *
                          (1.0 - 32.0 * kEps));
    if (x_low >= c.excess_limit) return -1.0;
  }
  return full_rolling_margin(r, c, y, rtol, atol);
}

double full_rolling_margin(const ContactRhs& r, const RollingCertificate& c, const Vec& y,
                           double rtol, double atol) {
  if (!c.possible) return -1.0;
  const double w = r.omega_bar, k = r.kappa;
  const double rho = 1.0 + y[0];
  const double rho_eq = c.rho_eq;
  const double dr = rho - rho_eq;
  // D = E - V(rho_eq), formed from differences so that no O(1) terms cancel.
  const double dV = dr * (rho + rho_eq) / 2.0 - w * w * std::log1p(dr / rho_eq) +
                    k * dr * (rho + rho_eq - 2.0) / 2.0;
  // Margins on D (kCertificateEnergyFactor, kCertificateSlackFactor): the change of D that an
  // error of the state within the integration tolerance (rtol |y| + atol per component) could
  // make, times ten, and a factor 2 on D itself.
  const double dV_drho = rho - w * w / rho + k * y[0];
  const double state_slack =
      std::abs(y[1]) * (rtol * std::abs(y[1]) + atol) + std::abs(dV_drho) * (rtol * rho + atol);
  const double D = kCertificateEnergyFactor * std::max(0.0, y[1] * y[1] / 2.0 + dV) +
                   kCertificateSlackFactor * state_slack;
  return margin_for_excess(r, rho_eq, D);
}

}  // namespace full_model_detail

using namespace full_model_detail;

void FullModel::Impl::set_slip(double sigma) {
  phase = ContactPhase::slip;
  contact.rhs.stick = false;
  contact.rhs.sigma = sigma;
}

// At s = 0: stick if the needed friction is inside the cone, else slip against it.
// Returns true when sticking.
bool FullModel::Impl::choose_at_zero_slip(Vec& y) {
  y[3] = params.omega_bar;
  ContactRhs probe = contact.rhs;
  probe.stick = true;
  const double f = probe.needed_friction(y), mn = params.mu * probe.normal(y);
  if (std::abs(f) <= mn) {
    phase = ContactPhase::stick;
    contact.rhs.stick = true;
    return true;
  }
  set_slip(f > 0.0 ? -1.0 : 1.0);
  return false;
}

// After each accepted step without an event: rolling precession as soon as the certificate holds,
// or (the fallback) after options.rolling_hold of settled sticking.
void FullModel::Impl::check_rolling(double t, const Vec& y) {
  const ContactRhs& rhs = contact.rhs;
  if (rhs.stick && !outcome) {
    const double margin = certain_rolling_margin(rhs, certificate, y, options.rtol, options.atol);
    if (margin > 0.0) {
      std::ostringstream os;
      os << "sticking at tau = " << t
         << ", certain for ever: over the stick phase's energy sublevel set the friction "
            "margin mu N - |F*| stays above "
         << margin;
      decide(Outcome::rolling_precession, os.str(), t);
      return;
    }
  }
  const bool settled = rhs.stick && std::abs(y[1]) < options.rolling_speed_tol &&
                       params.mu * rhs.normal(y) - std::abs(rhs.needed_friction(y)) > 0.0;
  if (!settled) {
    rolling_since = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (std::isnan(rolling_since)) rolling_since = t;
  if (t - rolling_since >= options.rolling_hold && !outcome) {
    std::ostringstream os;
    os << "sticking since tau = " << rolling_since << " with friction margin mu N - |F*| = "
       << params.mu * rhs.normal(y) - std::abs(rhs.needed_friction(y))
       << " > 0 and |rho'| < rolling_speed_tol, held for rolling_hold";
    decide(Outcome::rolling_precession, os.str(), t);
  }
}

}  // namespace whirlbench
