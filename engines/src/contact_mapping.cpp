#include "whirlbench/engines/contact_mapping.hpp"

#include <cmath>
#include <sstream>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/adapter_support.hpp"

namespace whirlbench::engines {

namespace {

// The contact both mappings take: K > 0 (N/m), eta in [0, 1), M_eff > 0 (kg), h > 0 (s).
void require_contact(double stiffness, double eta, double effective_mass, double time_step) {
  require_positive("contact_stiffness", stiffness);
  require_in_range("contact_damping", eta, 0.0, 1.0, true, false);
  require_positive("effective_mass", effective_mass);
  require_positive("time_step", time_step);
}

}  // namespace

void add_spring_damper_settings(std::map<std::string, std::string>& settings_used,
                                const SpringDamper& sd) {
  settings_used["contact_stiffness_effective"] = exact_text(sd.stiffness);
  settings_used["contact_damping_effective"] = exact_text(sd.damping);
}

SpringDamper effective_spring_damper(ContactMapping mapping, double stiffness, double eta,
                                     double effective_mass, double time_step) {
  require_contact(stiffness, eta, effective_mass, time_step);
  const double K = stiffness, M = effective_mass, h = time_step;
  if (mapping == ContactMapping::textbook) {
    return {K, 2.0 * eta * std::sqrt(M * K)};  // paper eq 3: c = 2 eta sqrt(M K)
  }
  // Discretisation-matched mapping. The backward-Euler step of x'' = -(K'x + c'x')/M,
  //   v1 = v0 - h/M (K' (x0 + h v1) + c' v1),  x1 = x0 + h v1,
  // has det = 1 / D and trace = (D + 1 - h^2 K'/M) / D with D = 1 + (h^2 K' + h c')/M. The exact
  // flow over h has det = exp(-2 eta w h) = 1/e^2 and trace = 2 cos(wd h) / e; equating gives
  // D = e^2 and h^2 K'/M = e^2 - 2 e cs + 1, hence the forms below.
  const double w = std::sqrt(K / M);
  const double wd = w * std::sqrt(1.0 - eta * eta);
  const double cs = std::cos(wd * h);
  // Written without cancellation at small h: e - 1 = expm1(eta w h), 1 - cs = 2 sin^2(wd h / 2),
  //   e^2 - 2 e cs + 1 = (e - cs)^2 + sin^2(wd h),   e cs - 1 = (e - 1) cs - (1 - cs).
  const double em1 = std::expm1(eta * w * h);
  const double half = std::sin(0.5 * wd * h);
  const double one_minus_cs = 2.0 * half * half;
  const double s = std::sin(wd * h);
  const double e_minus_cs = em1 + one_minus_cs;
  const double k_eff = M / (h * h) * (e_minus_cs * e_minus_cs + s * s);
  const double c_eff = 2.0 * M / h * (em1 * cs - one_minus_cs);
  return {k_eff, c_eff};
}

ErpCfm erp_cfm(const SpringDamper& sd, double time_step) {
  require_positive("time_step", time_step);
  require_finite("stiffness", sd.stiffness);
  require_finite("damping", sd.damping);
  const double denominator = time_step * sd.stiffness + sd.damping;  // h K + c (N s/m)
  // Relative to the terms, so that the matched mapping's eta = 0 limit (h K' + c' = 0 up to
  // rounding) is refused rather than turned into a huge CFM of rounding noise.
  const double scale = std::abs(time_step * sd.stiffness) + std::abs(sd.damping);
  if (!(denominator > 1e-12 * scale)) {
    std::ostringstream range;
    range << "h K + c > 0 (here h K = " << time_step * sd.stiffness << ", c = " << sd.damping
          << "): CFM = 1/(h K + c) would be infinite or negative. The matched mapping at "
             "eta = 0 has h K' + c' = Meff (e^2 - 1)/h = 0, i.e. an explicit spring with no "
             "ERP/CFM form; use eta > 0";
    throw InvalidParameter("h K + c", denominator, range.str());
  }
  return {time_step * sd.stiffness / denominator, 1.0 / denominator};
}

UnitSpringDamper unit_spring_damper(ContactMapping mapping, double stiffness, double eta,
                                    double effective_mass, double time_step) {
  require_contact(stiffness, eta, effective_mass, time_step);
  const double w = std::sqrt(stiffness / effective_mass);  // rad/s
  const double h = time_step;
  if (mapping == ContactMapping::textbook) {
    return {w * w, 2.0 * eta * w};  // K/M and c/M with c = 2 eta sqrt(M K) (paper eq 3)
  }
  // Matched to MuJoCo's explicit (symplectic Euler) step: det = 1 - h b = q^2 and
  // trace = 2 - h b - h^2 k = 2 q cos(wd h), q = exp(-eta w h) (contact_mapping.hpp). Written
  // without cancellation at small h: 1 - q^2 = -expm1(-2 eta w h) and 1 + q^2 - 2 q cos(wd h) = (1
  // - q)^2 + 4 q sin^2(wd h / 2).
  const double wd = w * std::sqrt(1.0 - eta * eta);
  const double q = std::exp(-eta * w * h);
  const double one_minus_q = -std::expm1(-eta * w * h);
  const double half = std::sin(0.5 * wd * h);
  const double k = (one_minus_q * one_minus_q + 4.0 * q * half * half) / (h * h);
  const double b = -std::expm1(-2.0 * eta * w * h) / h;
  return {k, b};
}

}  // namespace whirlbench::engines
