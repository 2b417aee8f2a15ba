// The impact map (paper Section 3, Figs 5-6): impacts and flights iterated from (u0, v0) before
// the first impact, handing over to continuous contact (Section 4) when impacts accumulate.
#pragma once

#include <optional>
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
  double theta = 0.0;                   // azimuth of the impact point (rad)
  ImpactRegime regime = ImpactRegime::stick;
};

struct SequenceOptions {
  int max_impacts = 100000;   // a limit: reaching it gives Outcome::undecided
  double u_min = 1.0e-8;      // below this u the accumulation hands over to continuous contact
  int keep_first = 20;        // how many impacts to keep in SequenceResult::first
  FlightMethod flight = FlightMethod::exact;
};

struct SequenceResult {
  Outcome outcome = Outcome::undecided;
  bool contact_reached = false;      // the impacts accumulated into continuous contact
  int impacts = 0;                   // number of impacts computed
  double tau = 0.0;                  // time of the last impact (or of the hand-over)
  std::vector<ImpactRecord> first;   // the first keep_first impacts
  std::optional<double> Omega_bar_0;              // v omega_bar at the hand-over
  std::optional<PrecessionEvolution> precession;  // Section 4 from the hand-over
  std::optional<double> v_inf;       // xi = 0: the closed-form limit of v
  double u_min = 0.0;                // the option used, reported
};

// Iterates eqs 7-10 and the flight map. Requires mu >= 0, eta, xi in [0, 1), omega_bar > 0,
// u0 > 0. For xi = 0 with eta > 0 the impacts accumulate with v -> v_inf (closed form).
SequenceResult impact_sequence(double mu, double eta, double xi, double omega_bar, double u0,
                               double v0, const SequenceOptions& options = {});

// xi = 0 closed-form limit: v_inf = 1 if |1 - v0| <= mu (1 + X) u0 / (1 - X), else
// v0 -/+ mu (1 + X) u0 / (1 - X) (towards 1). Requires eta in (0, 1).
double undamped_limit_velocity(double mu, double eta, double u0, double v0);

}  // namespace whirlbench
