// Scenario helpers for the experiments, on top of the engines' shared scenarios
// (whirlbench/engines/scenarios.hpp: impacts at chosen onset phases, runs from continuous
// contact, the exact integrator's answers) and run loop (whirlbench/engines/run.hpp). Only the
// Engine interface, the Registry and the Observer are used: no engine's native header.
#pragma once

#include <functional>
#include <string>

#include "harness/experiment.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/observer.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scaling.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace whirlbench::harness {

// The SI scene for scaled groups on the common scene parameters (mass, gap, omegaB, r/(R - r),
// kappa from scene_params). Spin negative (core/conventions.hpp); initial state at rest.
Scene make_scene(const json& scene_params, double mu, double eta, double xi, double omega_bar);

// Settings for a scene with h = h_over_T * T, T = pi sqrt(M/K) (s).
engines::EngineSettings make_settings(const json& scene_params, const Scene& s, double h_over_T,
                                      const std::string& mapping, const std::string& bore,
                                      const std::string& variant);

// The scaled orbital rate Omega_bar = theta_dot / omegaB of a sample (Section 4).
double Omega_bar_of(const Scene& s, const engines::Sample& sample);
// Scaled orbital rate theta' = (x vy - y vx) / |z|^2 of a scaled state of the integrator.
double orbital_rate(const ModelState& z);
// A sample's position in units of R - r.
void scaled_position(const Scene& s, const engines::Sample& sample, double& x, double& y);

// A fresh engine instance for a case (the registry throws InvalidParameter for an unknown one),
// wrapped so that its cost (thread CPU seconds, simulated seconds) is booked for guarded().
engines::EnginePtr make_engine(const RunContext& ctx, const Case& c);

json health_json(const engines::Health& h);
json healthy_json();
bool is_healthy(const json& health);

// Regime of an impact from its record: stick if it stuck at all, else the slip's direction
// (eqs 8-10: reverse slip raises v, forward slip lowers it).
ImpactRegime classify_regime(double v_minus, double v_plus, bool stuck);

// Runs a case's body: catches what an engine may throw and records it (UnsupportedFeature ->
// skipped, anything else -> error, with the message; an engine that threw inside run_engine, the
// observer's engine_failure, -> error too), writes what every engine run of the
// body measured (record_run_measures), whatever the experiment, and adds the engines' cost to the
// result's timing: engine_cpu_s, simulated_s, engine_steps and engine_cpu_s_per_simulated_s.
CaseResult guarded(const std::function<CaseResult()>& body);

// Into measured: contact_points_max and contact_points_mean (the engine's contact points per step
// over the steps in contact, null mean without contact); into errors: the contact-model
// deviations of engines/observer.hpp ModelDeviations (friction_power_ratio_max, slip_in_cone_max,
// normal_force_error, restitution_excess_max; null when not measured).
void record_run_measures(CaseResult& r, const engines::RunCollector& runs);

// Helpers for summaries.
std::string engine_label(const json& record);  // "bullet", "ode:quickstep"
// "matched/exact"; "rigid/exact" for a rigid engine; "exact integrator" for an engine exact between
// steps (from the record's reference.scored_against, written by mark_yardstick).
std::string setting_label(const json& record);
// Into r.reference: "scored_against", the yardstick of the case's engine (to_string(Yardstick)).
void mark_yardstick(CaseResult& r, const engines::Capabilities& caps);
// Why settings were not planned (settings_not_planned's rules, seen from the records: a rigid
// engine among them and more than one mapping in params["mappings"]); an array of sentences.
json not_planned_notes(const json& params, const std::vector<json>& records);
// The summary's "not_planned" sentences as report text (nothing when there are none).
void write_not_planned(ReportBuilder& out, const json& summary);
// The yardstick a record was scored against (mark_yardstick); reference_integrator if absent.
Yardstick record_yardstick(const json& record);
json settings_used_json(const std::map<std::string, std::string>& used);

}  // namespace whirlbench::harness
