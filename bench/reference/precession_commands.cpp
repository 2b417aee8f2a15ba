// `reference precession-limit` (eqs 20-21) and `reference precession-rate` (eqs 22-24,
// corrected): continuous contact, Section 4. The closed forms are core/precession.hpp.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "common/bad_input.hpp"
#include "reference/runner.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench::cli::reference {

Json precession_json(const PrecessionEvolution& e) {
  Json j = Json::object();
  j["case"] = to_string(e.precession_case);
  j["end"] = to_string(e.end);
  set_number(j, "tau_end", e.tau_end,
             "neither rolling nor loss of contact is ever reached (the last phase never ends)");
  Json phases = Json::array();
  for (const PrecessionPhase& ph : e.phases) {
    Json q = Json::object();
    q["law"] = ph.law;
    set_number(q, "tau_begin", ph.tau_begin);
    set_number(q, "tau_end", ph.tau_end, "the phase never ends");
    set_number(q, "Omega_bar_begin", ph.Omega_bar_begin);
    set_number(q, "Omega_bar_end", ph.Omega_bar_end);
    phases.push_back(q);
  }
  j["phases"] = phases;
  return j;
}

namespace {

constexpr const char* kNoLimit =
    "mu = 0: no precession limit (eq 20: omega_bar_lim = xi/mu + sqrt(1 + (xi/mu)^2) is "
    "unbounded; without friction nothing drives the orbit towards rolling)";

void check_limit(Point& p) {
  const int si = int(p.has("omegaB")) + int(p.has("R")) + int(p.has("r"));
  if (si != 0 && si != 3) {
    throw BadInput("precession-limit: eq 21 needs all of --omegaB, --R and --r (or a --scene)");
  }
  if (si == 3 && !(p.real("R") > p.real("r"))) {
    throw InvalidParameter("--R", p.real("R"),
                           "(r, inf) with r = " + std::to_string(p.real("r")) + " m");
  }
}

Json limit(const Point& p) {
  const double mu = p.real("mu"), xi = p.real("xi");
  Json j = Json::object();
  const auto lim = precession_limit(mu, xi);
  if (mu > 0.0 && !std::isfinite(xi / mu)) {
    // A subnormal mu: xi / mu overflows a double, and eq 20 with it.
    const std::string note = fmt::format(
        "mu = {} is so small that xi / mu = {} / {} overflows a double (it exceeds 1.8e308): "
        "eq 20's limit is beyond any finite spin, as for mu = 0",
        mu, xi, mu);
    j["omega_bar_lim"] = nullptr;
    j["note"] = note;
    if (p.has("omegaB")) {
      j["omega_lim"] = nullptr;
      j["omega_lim_note"] = note;
    }
    return j;
  }
  if (lim) {
    j["omega_bar_lim"] = *lim;
    j["alpha"] = xi / mu;
    j["beta"] = std::sqrt(1.0 + (xi / mu) * (xi / mu));
  } else {
    j["omega_bar_lim"] = nullptr;
    j["note"] = kNoLimit;
  }
  if (p.has("omegaB")) {
    const auto lim_si = precession_limit_si(mu, xi, p.real("omegaB"), p.real("R"), p.real("r"));
    if (lim_si) {
      j["omega_lim"] = *lim_si;
    } else {
      j["omega_lim"] = nullptr;
      j["omega_lim_note"] = kNoLimit;
    }
  }
  if (p.has("kappa")) {
    const auto th = rolling_threshold_finite_stiffness(mu, xi, p.real("kappa"));
    if (th) {
      j["omega_bar_threshold_kappa"] = *th;
    } else {
      j["omega_bar_threshold_kappa"] = nullptr;
      j["omega_bar_threshold_kappa_note"] = "no rolling threshold at this stiffness (mu = 0?)";
    }
  }
  return j;
}

Json rate(const Point& p) {
  const PrecessionEvolution e =
      precession_evolution(p.real("mu"), p.real("xi"), p.real("omega_bar"), p.real("Omega0"));
  const double tau = p.real("tau");
  Json j = Json::object();
  const auto Omega = e.Omega_bar_at(tau);
  if (Omega) {
    j["Omega_bar"] = *Omega;
    j["in_contact"] = true;
  } else {
    j["Omega_bar"] = nullptr;
    j["in_contact"] = false;
    j["Omega_bar_note"] = "contact was lost before this time";
  }
  j["rolling"] = e.end == PrecessionEnd::rolling && tau >= e.tau_end;
  Json phase = nullptr;
  for (const PrecessionPhase& ph : e.phases) {
    if (tau >= ph.tau_begin && tau <= ph.tau_end) {
      phase = ph.law;
      break;
    }
  }
  j["law_at_tau"] = phase;
  Json summary = precession_json(e);
  for (auto it = summary.begin(); it != summary.end(); ++it) j[it.key()] = *it;
  return j;
}

}  // namespace

CommandSpec limit_command() {
  Param omegaB =
      optional_real_option("omegaB", "bending frequency omegaB (rad/s), for eq 21", above(0.0));
  omegaB.from_scene = [](const Scene& s) { return s.bending_frequency; };
  omegaB.scene_field = "bending_frequency";
  Param R = optional_real_option("R", "bore radius R (m), for eq 21", above(0.0));
  R.from_scene = [](const Scene& s) { return s.bore_radius; };
  R.scene_field = "bore_radius";
  Param r = optional_real_option("r", "disk radius r (m), for eq 21", above(0.0));
  r.from_scene = [](const Scene& s) { return s.disk_radius; };
  r.scene_field = "disk_radius";
  Param kappa = kappa_param();
  kappa.required = false;
  kappa.help += "; given: the finite-stiffness rolling threshold too";
  return {
      .name = "precession-limit",
      .summary = "the precession limit omega_bar_lim (eq 20) and |omega|_lim in rad/s (eq 21)",
      .params = {mu_param(), xi_param(), omegaB, R, r, kappa},
      .check = check_limit,
      .compute = limit,
      .units = {{"omega_bar_lim", "1 (r |omega| / ((R - r) omegaB))"}, {"omega_lim", "rad/s"}},
  };
}

CommandSpec rate_command() {
  return {
      .name = "precession-rate",
      .summary = "Omega_bar(tau) in continuous contact from Omega_bar_0 (eqs 22-24, corrected)",
      .params = {mu_param(), xi_param(), omega_bar_param(),
                 real_option("Omega0", "orbital rate theta' at tau = 0 (scaled, Omega_bar_0)"),
                 real_option("tau", "scaled time at which Omega_bar is wanted", at_least(0.0))},
      .compute = rate,
      .units = {{"Omega_bar", "omegaB (scaled orbital rate theta')"}, {"tau", "1 / omegaB"}},
  };
}

}  // namespace whirlbench::cli::reference
