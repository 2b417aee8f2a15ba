#include "whirlbench/engines/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/bore_polygon.hpp"
#include "whirlbench/engines/scaling.hpp"

namespace whirlbench::engines {

Scene default_si_scene(const ScaledParameters& p) {
  return Scene::from_scaled(p, SiReference{});
}

InitialState state_arriving_at_wall(const Scene& scene, double u0, double v0, double arrival_time) {
  require_finite("u0", u0);
  require_finite("v0", v0);
  require_in_range("arrival_time", arrival_time, 0.0, std::numeric_limits<double>::infinity(), true,
                   false);
  const double spin_speed = scene.disk_radius * std::abs(scene.spin);  // r |omega| (m/s)
  InitialState wall;
  wall.rho = scene.gap();
  wall.theta = 0.0;
  wall.rho_dot = u0 * spin_speed;
  wall.theta_dot = v0 * spin_speed / scene.gap();
  return propagate_free_si(scene, wall, -arrival_time);
}

ImpactObservation run_impact(Engine& engine, const Scene& scene, const EngineSettings& settings,
                             double u0, double v0, double phase, int steps_before,
                             const ObserverOptions& observer) {
  require_in_range("phase", phase, 0.0, 1.0, true, false);
  if (steps_before < 1) throw InvalidParameter("steps_before", steps_before, "[1, inf)");
  // Resolved once (0 -> T/50) and handed down resolved to run_engine and the engine.
  EngineSettings resolved = settings;
  resolved.time_step = settings.resolved_time_step(scene);
  const double h = resolved.time_step;
  ImpactObservation out;
  out.arrival_time = (steps_before + phase) * h;
  Scene s = scene;
  s.initial = state_arriving_at_wall(scene, u0, v0, out.arrival_time);

  const double window = observer.impact_duration_factor * scene.contact_duration();
  RunOptions opt;
  opt.observer = observer;
  opt.stop_on_outcome = false;
  // Long enough for the impact and the window after it, in steps (a coarse step may need many).
  opt.duration = out.arrival_time + 10.0 * window + 10.0 * h;
  opt.stop_when = [window](const Observer& o) {
    const auto& c = o.contacts();
    return !c.empty() && !o.in_contact() && c.back().ended &&
           o.time() >= c.front().onset_time + window;
  };
  out.run = run_engine(engine, s, resolved, opt);
  const auto& contacts = out.run.contacts;
  if (contacts.empty()) return out;
  const double onset = contacts.front().onset_time;
  ObservedContact merged = contacts.front();
  int n = 0;
  for (const auto& c : contacts) {
    if (c.onset_time > onset + window) break;
    ++n;
    merged.exit_time = c.exit_time;
    merged.u_plus = c.u_plus;
    merged.v_plus = c.v_plus;
    merged.ended = c.ended;
    if (n > 1) {
      merged.peak_penetration = std::max(merged.peak_penetration, c.peak_penetration);
      merged.peak_normal_force = std::max(merged.peak_normal_force, c.peak_normal_force);
      merged.time_sticking += c.time_sticking;
      merged.samples += c.samples;
    }
  }
  out.contact = merged;
  out.contacts = n;
  out.observed = merged.ended;
  out.restitution = merged.u_minus > 0.0 ? merged.u_plus / merged.u_minus : 0.0;
  return out;
}

ImpactStatistics measure_impact(Engine& engine, const Scene& scene, const EngineSettings& settings,
                                double u0, double v0, int phases, const ObserverOptions& observer) {
  if (phases < 1) throw InvalidParameter("phases", phases, "[1, inf)");
  ImpactStatistics st;
  st.phases = phases;
  st.all_observed = true;
  st.restitution_min = st.v_plus_min = std::numeric_limits<double>::infinity();
  st.restitution_max = st.v_plus_max = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < phases; ++k) {
    ImpactObservation obs =
        run_impact(engine, scene, settings, u0, v0, (k + 0.5) / phases, 3, observer);
    if (!obs.run.health.ok() && st.health.ok()) st.health = obs.run.health;
    st.all_observed = st.all_observed && obs.observed;
    st.restitution_mean += obs.restitution / phases;
    st.restitution_min = std::min(st.restitution_min, obs.restitution);
    st.restitution_max = std::max(st.restitution_max, obs.restitution);
    st.v_plus_mean += obs.contact.v_plus / phases;
    st.v_plus_min = std::min(st.v_plus_min, obs.contact.v_plus);
    st.v_plus_max = std::max(st.v_plus_max, obs.contact.v_plus);
    st.time_sticking_mean += obs.contact.time_sticking / phases;
    st.max_contacts = std::max(st.max_contacts, obs.contacts);
    st.per_phase.push_back(std::move(obs));
  }
  return st;
}

ContactEvent reference_impact(const Scene& scene, double u0, double v0, double rtol) {
  const ScaledParameters p = scene.scaled();
  IntegratorOptions opt;
  opt.rtol = rtol;
  FullModel model(p, state_before_impact(p, u0, v0), opt);
  // Advance in tenths of the contact duration until the first contact has ended.
  const double dtau = 0.1 * scene.contact_duration() * scene.bending_frequency;
  for (int i = 1; i <= 100000; ++i) {
    model.advance_to(i * dtau);
    const auto& c = model.contacts();
    if (!c.empty() && c.front().ended) return c.front();
  }
  throw InvalidParameter("u0", u0, "an impact that ends (the reference contact did not end)");
}

InitialState state_in_contact_si(const Scene& scene, double Omega_bar_0) {
  return scene.si_state(state_in_contact(scene.scaled(), Omega_bar_0));
}

InitialState state_in_contact_si(const Scene& scene, double Omega_bar_0,
                                 const EngineSettings& settings) {
  InitialState st = state_in_contact_si(scene, Omega_bar_0);
  if (settings.bore != BoreKind::faceted) return st;
  const BorePolygon polygon(scene.bore_radius, settings.facets);
  const double rho = st.rho - (scene.bore_radius - polygon.wall_radius(st.theta));
  st.theta_dot *= st.rho / rho;  // the same tangential speed rho theta_dot
  st.rho = rho;
  return st;
}

ContactRunResult run_from_contact(Engine& engine, const Scene& scene,
                                  const EngineSettings& settings, double Omega_bar_0,
                                  double duration, double hold, double average_after,
                                  const ObserverOptions& observer) {
  Scene s = scene;
  s.initial = state_in_contact_si(scene, Omega_bar_0, settings);
  ContactRunResult out;
  SteadyContact& st = out.steady;
  const double M = scene.mass, wB = scene.bending_frequency;
  RunOptions opt;
  opt.duration = duration;
  opt.hold = hold;
  opt.observer = observer;
  opt.stop_on_outcome = true;
  opt.on_sample = [&](const Sample& smp) {
    if (smp.time < average_after || !(smp.normal_force > 0.0)) return;
    const PolarKinematics p = polar(smp.x, smp.y, smp.vx, smp.vy);
    const double vt = p.tangential_velocity;
    st.samples += 1;
    st.normal_force_mean += smp.normal_force;
    st.centripetal_mean += M * (vt * vt / p.rho - wB * wB * p.rho);
    st.Omega_bar_mean += vt / p.rho / wB;
    st.rho_mean += p.rho;
  };
  out.run = run_engine(engine, s, settings, opt);
  if (st.samples > 0) {
    const double n = st.samples;
    st.normal_force_mean /= n;
    st.centripetal_mean /= n;
    st.Omega_bar_mean /= n;
    st.rho_mean /= n;
  }
  return out;
}

ModelResult reference_from_contact(const Scene& scene, double Omega_bar_0, double duration,
                                   double hold, double rtol) {
  const ScaledParameters p = scene.scaled();
  IntegratorOptions opt;
  opt.rtol = rtol;
  opt.tau_max = duration * scene.bending_frequency;
  opt.rolling_hold = hold * scene.bending_frequency;
  return simulate(p, state_in_contact(p, Omega_bar_0), opt);
}

}  // namespace whirlbench::engines
