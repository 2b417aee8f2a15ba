// An exact event-driven integrator of the full model (paper eqs 1-5) at finite contact stiffness.
// Scaled units and signs: core/conventions.hpp. In Cartesian coordinates about the bore centre,
//   z'' + 2 xi z' + z = F_n n + F_t t,   n = z / |z|,  t = i n (the rolling direction),
//   F_n = min(0, -kappa (rho - 1) - 2 eta sqrt(kappa) rho')  while rho > 1, else 0   (eq 3)
//   slip s = rho theta' - omega_bar (contact point on the disk's surface)
//   sliding: F_t = -mu |F_n| sign(s)  (eq 4);  sticking: s = 0 and |F_t| <= mu |F_n|  (eq 5).
// Flights are solved in closed form; contact phases by an adaptive high-order Runge-Kutta method
// with dense output and located events (contact exit at zero force; slip to stick when the slip
// reaches zero; stick to slip when the needed friction reaches mu N). Sticking is a true
// constraint (no regularised friction).
//
// Events are located on the dense output by TOMS 748 and the state at each event is then computed
// by controlled steps from the last accepted step to the event time, so that event states carry
// the integration's full accuracy. Observations (advance_to, trajectory samples) never change the
// integration itself: a run gives the same trajectory however it is advanced.
//
// Grazing (a flight whose largest |z| touches the wall with zero radial speed, to rounding) is a
// touch, not a contact: no contact is recorded and the flight goes on. With xi = 0 a touch
// repeats every period: the outcome is grazing_orbit.
//
// Outcomes of run() (ModelResult::reason says which rule decided):
//   loss_of_contact     in flight, and the closed-form flight never reaches the wall again (exact);
//   rolling_precession  sticking, and certain to stick for ever: over the energy sublevel set of
//                       the stick phase (its radial energy can only fall) the contact stays
//                       pressed and the needed friction inside the cone (full_model/stick.cpp,
//                       certain_rolling_margin); or, as a fallback, sticking with a positive
//                       friction margin mu N - |F*| and |rho'| below rolling_speed_tol, held for
//                       rolling_hold;
//   grazing_orbit       xi = 0 and the orbit cannot press on the wall: a touch; or eta > 0,
//                       omega_bar <= 1 and |v_t| <= 1 at an onset (friction cannot raise |v_t|
//                       above 1); or u- < grazing_speed_tol with |v_t| <= 1; or, at a limit, u-
//                       still falling over the last contacts with |v_t| <= 1;
//   persistent_impacts  a limit reached while impacts go on (max_contacts, or at tau_max with at
//                       least 3 contacts begun in the last quarter of the run);
//   undecided           tau_max reached otherwise (e.g. a long sliding or vibrating contact).
// Contact events are located by sampling each accepted step at 4 points (and its ends): an event
// function that dips through zero and back within a quarter of an error-controlled step is not
// seen. Touching events at a phase's start are resolved from the dense output's maximum.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "whirlbench/core/outcome.hpp"
#include "whirlbench/core/scene.hpp"

namespace whirlbench {

// The integrator's parameters are the scene's scaled groups (ScaledParameters, core/scene.hpp: mu,
// eta, xi, omega_bar, kappa; radius_ratio is not read) and its state is ModelState (scene.hpp).

enum class ContactPhase { flight, slip, stick };
std::string to_string(ContactPhase phase);

// One contact, from onset to exit.
struct ContactEvent {
  double tau_onset = 0.0, tau_exit = 0.0;
  double u_minus = 0.0, v_minus = 0.0;  // at onset, / (r |omega|) (normal speed positive)
  double u_plus = 0.0, v_plus = 0.0;    // at exit, / (r |omega|) (normal speed positive inward)
  double peak_penetration = 0.0;        // max (rho - 1), scaled
  double peak_normal_force = 0.0;       // max N, scaled by M omegaB^2 (R - r)
  double time_sticking = 0.0;           // scaled time spent in stick during this contact
  double tau_first_stick = std::numeric_limits<double>::quiet_NaN();  // first stick (NaN: none)
  int stick_slip_transitions = 0;
  bool ended = false;  // false while the contact is still going on
};

struct TrajectorySample {
  double tau = 0.0;
  ModelState state;
  ContactPhase phase = ContactPhase::flight;
  double normal_force = 0.0;    // N >= 0, scaled
  double friction_force = 0.0;  // F_t, scaled, positive in the rolling direction
  double slip = 0.0;            // rho theta' - omega_bar, scaled (exactly 0 while sticking)
};

struct IntegratorOptions {
  double rtol = 1.0e-10;             // relative tolerance of the contact-phase integration
  double atol = 1.0e-13;             // absolute tolerance (scaled units)
  double tau_max = 2000.0;           // time limit: reaching it gives Outcome::undecided
  int max_contacts = 100000;         // contact limit: reaching it gives Outcome::undecided
  double trajectory_interval = 0.0;  // > 0: record a sample every so much scaled time
  // Rolling precession is declared as soon as it is certain (see the outcomes above), or else
  // after sticking continuously this long with a friction margin and a radial speed below
  // rolling_speed_tol (scaled).
  double rolling_hold = 50.0;
  double rolling_speed_tol = 1.0e-7;
  // xi = 0 only: impacts whose normal speed u- falls below this (units of r |omega|) with
  // |v-| omega_bar <= 1 have converged onto an orbit that grazes the wall: Outcome::grazing_orbit.
  double grazing_speed_tol = 1.0e-10;
};
// Throws InvalidParameter naming the field, its value and the valid range.
void validate(const IntegratorOptions& o);

struct ModelResult {
  Outcome outcome = Outcome::undecided;
  std::string reason;  // how the outcome was decided
  double tau_end = 0.0;
  ModelState final_state;
  ContactPhase final_phase = ContactPhase::flight;
  std::vector<ContactEvent> contacts;
  std::vector<TrajectorySample> trajectory;
  std::int64_t rhs_evaluations = 0;  // right-hand-side evaluations of the contact phases
  std::int64_t steps = 0;            // accepted Runge-Kutta steps of the contact phases
  int touches = 0;                   // grazing touches of the wall (no contact)
};

// A resumable integrator: the reference engine steps it, simulate() runs it to an outcome.
class FullModel {
 public:
  FullModel(const ScaledParameters& p, const ModelState& initial, const IntegratorOptions& options,
            double tau0 = 0.0);
  // Value semantics: a copy is an independent model at the same point of the same integration
  // (advancing one never moves the other), and continues exactly as the original would.
  FullModel(const FullModel& other);
  FullModel& operator=(const FullModel& other);
  FullModel(FullModel&&) noexcept;
  FullModel& operator=(FullModel&&) noexcept;
  ~FullModel();

  // Integrates exactly (through every event) to the given time (>= tau()).
  void advance_to(double tau);
  // Integrates until an outcome is decided or a limit is reached (options.tau_max,
  // options.max_contacts). The model stays usable: advance_to may continue it.
  ModelResult run();

  double tau() const;
  const ModelState& state() const;
  ContactPhase phase() const;
  double normal_force() const;    // N >= 0 (scaled)
  double friction_force() const;  // F_t (scaled)
  double slip() const;            // rho theta' - omega_bar (scaled)
  // The contacts as far as the integration has gone: it may be up to one step (<= 0.05) or one
  // event ahead of tau(); recorded events (onsets, exits) are final.
  const std::vector<ContactEvent>& contacts() const;
  std::int64_t rhs_evaluations() const;
  std::int64_t steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Initial states used by the command line and the tests.
// At the wall (rho = 1, theta = 0) moving outward with normal speed u0 and tangential velocity
// v0 (units of r |omega|), zero contact force: the state just before a first impact.
// Requires u0 >= 0 and v0 finite.
ModelState state_before_impact(const ScaledParameters& p, double u0, double v0);
// Sliding contact at the static penetration for tangential speed rho theta' = Omega_bar_0
// (Omega_bar_0 = omega_bar is rolling): rho' = 0, theta = 0, and rho the root > 1 of the radial
// balance v_t^2 / rho = rho + kappa (rho - 1), i.e. (1 + kappa) rho^2 - kappa rho - v_t^2 = 0.
// Requires |Omega_bar_0| > 1 (otherwise no contact force can balance it).
ModelState state_in_contact(const ScaledParameters& p, double Omega_bar_0);

ModelResult simulate(const ScaledParameters& p, const ModelState& initial,
                     const IntegratorOptions& options = {});

}  // namespace whirlbench
