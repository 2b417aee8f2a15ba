#include "whirlbench/core/impact_law.hpp"

#include <cmath>
#include <limits>

#include "name_table.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench {
namespace {

void require_eta(double eta) {
  require_in_range("eta", eta, 0.0, 1.0, true, false);
}

}  // namespace

double release_phase(double eta) {
  require_eta(eta);
  const double wd = std::sqrt(1.0 - eta * eta);
  // Force K x + c x' of x = (V/wd) e^{-eta t} sin(wd t) (units sqrt(M/K)) is
  // V e^{-eta t} [(1 - 2 eta^2)/wd sin(wd t) + 2 eta cos(wd t)]: zero at wd t = phi.
  return std::atan2(2.0 * eta * wd, 2.0 * eta * eta - 1.0);
}

double restitution_coefficient(double eta) {
  // Eq 7, branch-free: the velocity at release is -V exp(-eta phi / wd) because
  // cos(phi) - (eta/wd) sin(phi) = -1 at the release phase.
  const double phi = release_phase(eta);
  return std::exp(-eta * phi / std::sqrt(1.0 - eta * eta));
}

double contact_duration(double eta) {
  // Eq 25 corrected: the printed tau_I = phi misses the division by the damped frequency.
  const double phi = release_phase(eta);
  return phi / std::sqrt(1.0 - eta * eta);
}

double restitution_at_zero_penetration(double eta) {
  require_eta(eta);
  return std::exp(-kPi * eta / std::sqrt(1.0 - eta * eta));
}

double restitution_coefficient_printed(double eta) {
  require_eta(eta);
  const double a = 1.0 / std::sqrt(1.0 - eta * eta);             // eq 7
  const double b = 1.0 / (a * (2.0 * eta * eta - 1.0));          // eq 7
  return std::exp(-a * eta * (std::atan(2.0 * b * eta) + kPi));  // eq 7 as printed
}

double contact_duration_printed(double eta) {
  require_eta(eta);
  const double s = std::sqrt(1.0 - eta * eta);
  return std::atan(2.0 * eta * s / (2.0 * eta * eta - 1.0)) + kPi;  // eq 25 as printed
}

std::string_view to_string(ImpactRegime regime) {
  constexpr detail::NameTable<ImpactRegime, 3> kNames{{{
      {ImpactRegime::reverse_slip, "reverse_slip"},
      {ImpactRegime::stick, "stick"},
      {ImpactRegime::forward_slip, "forward_slip"},
  }}};
  return kNames.name(regime, "stick");
}

ImpactOutcome apply_impact_law_with_restitution(double mu, double X, double u_minus,
                                                double v_minus) {
  ImpactOutcome out;
  out.u_plus = X * u_minus;          // eq 7: u+ = X u-
  out.q = mu * (1.0 + X) * u_minus;  // the largest tangential impulse, mu times the normal one
  if (v_minus < 1.0 - out.q) {       // eq 8: reverse slip throughout
    out.v_plus = v_minus + out.q;
    out.regime = ImpactRegime::reverse_slip;
  } else if (v_minus > 1.0 + out.q) {  // eq 10: forward slip throughout
    out.v_plus = v_minus - out.q;
    out.regime = ImpactRegime::forward_slip;
  } else {  // eq 9: the slip reaches zero, then sticks
    out.v_plus = 1.0;
    out.regime = ImpactRegime::stick;
  }
  return out;
}

ImpactOutcome apply_impact_law(double mu, double eta, double u_minus, double v_minus) {
  require_in_range("mu", mu, 0.0, std::numeric_limits<double>::infinity(), true, false);
  require_in_range("u_minus", u_minus, 0.0, std::numeric_limits<double>::infinity(), true, false);
  require_finite("v_minus", v_minus);
  return apply_impact_law_with_restitution(mu, restitution_coefficient(eta), u_minus, v_minus);
}

}  // namespace whirlbench
