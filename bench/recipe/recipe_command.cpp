// `whirlbench recipe`: the native contact parameters that make an engine's contact a Kelvin-Voigt
// wall of stiffness K and damping ratio eta for a contact of effective mass M_eff at step h, each
// with where it goes in the engine's own API, and what the bench measured for that choice
// (engines/recipe.hpp, measure_recipe). Every engine plugin provides its recipe through
// Engine::recipe(); this file only gathers the request, asks the engine, measures and prints.
//
//   whirlbench recipe --engine ENGINE[:VARIANT] --stiffness K --damping-ratio ETA --mass M
//                     --step H [--mapping textbook|matched|both] [--friction MU]
//                     [--scene FILE] [--set KEY=VALUE] [--format json|table] [--no-measure]
//   whirlbench recipe --table-for-docs      (docs/recipes.md, generated)
//
// Values: an explicit option wins over --set, which wins over --scene (contact_stiffness,
// contact_damping, mass, friction of a scene file; the step is never in a scene). Every value is
// checked before an engine is loaded (exit 2 naming the parameter, its value and the range); a
// mapping that does not exist at the request (a step the contact cannot be resolved at, the
// matched ERP/CFM at eta = 0) exits 2 with the engine's reason and the largest usable h.
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/bad_input.hpp"
#include "common/commands.hpp"
#include "common/json_output.hpp"
#include "common/scene_io.hpp"
#include "common/table.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/recipe.hpp"
#include "whirlbench/engines/registry.hpp"

namespace whirlbench::cli {

namespace {

namespace eng = whirlbench::engines;

struct RecipeOptions {
  std::string engine;
  std::optional<double> stiffness, damping_ratio, mass, step, friction;
  std::string mapping = "both";
  std::string scene_file;
  std::vector<std::string> sets;
  std::string format = "json";
  bool no_measure = false;
  bool table_for_docs = false;
};

Json json_without(const Json& j, std::initializer_list<const char*> keys) {
  Json out = j;
  for (const char* k : keys) out.erase(k);
  return out;
}

std::string g(double x, int digits = 6) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

Json recipe_json(const eng::Recipe& r, const eng::RecipeRequest& q) {
  Json j;
  j["mapping"] = r.mapping_applies ? eng::to_string(r.mapping) : "does not apply";
  j["contact_law"] = eng::to_string(r.contact_law);
  Json params = Json::array();
  for (const auto& p : r.parameters) {
    Json pj;
    pj["name"] = p.name;
    set_number(pj, "value", p.value);
    pj["unit"] = p.unit;
    pj["where"] = p.where;
    params.push_back(pj);
  }
  j["parameters"] = params;
  Json t;
  set_number(t, "stiffness_N_per_m", r.stiffness_effective);
  set_number(t, "damping_N_s_per_m", r.damping_effective);
  set_number(t, "restitution_X_eq7", r.restitution_target);
  set_number(t, "restitution_classic_zero_depth", r.restitution_classic);
  set_number(t, "contact_duration_s", r.contact_duration);
  set_number(t, "contact_duration_steps", r.contact_steps);
  set_number(t, "largest_step_s", r.largest_step,
             "no limit: the step does not enter this engine's contact");
  j["contact"] = t;
  const auto& m = r.measured;
  Json mj;
  if (!m.scene.empty()) {
    mj["measured"] = m.measured;
    set_number(mj, "restitution", m.measured ? m.restitution : NAN,
               "the impact was not observed or the run was unhealthy");
    set_number(mj, "restitution_reference", m.restitution_reference);
    set_number(mj, "restitution_error", m.measured ? m.restitution_error : NAN, "not measured");
    set_number(mj, "contact_steps", m.measured ? m.contact_steps : NAN, "not measured");
    if (q.friction > 0.0) {
      mj["sticking_measured"] = m.sticking_measured;
      mj["sticking_survives"] = m.sticking_survives;
      set_number(mj, "v_plus", m.sticking_measured ? m.v_plus : NAN, "not measured");
      set_number(mj, "v_plus_reference", m.v_plus_reference);
      set_number(mj, "sticking_band", m.sticking_band);
    } else {
      mj["sticking"] = "not measured: friction 0 (give --friction)";
    }
    set_number(mj, "largest_usable_step_s", m.largest_usable_step, "not searched");
    if (std::isfinite(m.largest_usable_step)) {
      set_number(mj, "largest_usable_step_over_T",
                 m.largest_usable_step / eng::contact_time_scale(q));
    }
    set_number(mj, "usable_error", m.usable_error);
    mj["scene"] = m.scene;
    j["measured"] = mj;
  } else {
    j["measured"] = "not measured (--no-measure)";
  }
  Json notes = Json::array();
  for (const auto& n : r.notes) notes.push_back(n);
  if (m.measured && std::isfinite(m.largest_usable_step) && q.time_step > m.largest_usable_step) {
    notes.push_back("h = " + g(q.time_step) + " s is above the largest usable step " +
                    g(m.largest_usable_step) + " s of this mapping (restitution error within " +
                    g(100.0 * m.usable_error) + " % on the bench's step grid)");
  }
  j["notes"] = notes;
  return j;
}

// `--format table`: the request, then per recipe its parameters (name, value, unit, where), the
// contact's derived numbers, what was measured, and the notes, for people.
std::string recipe_table(const Json& out) {
  std::ostringstream t;
  Json head = out;
  head.erase("recipes");
  t << render_table(head);
  for (const Json& r : out.at("recipes")) {
    t << "\nrecipe (mapping " << r.at("mapping").get<std::string>() << ", "
      << r.at("contact_law").get<std::string>() << " contact)\n";
    for (const Json& p : r.at("parameters")) {
      t << "  " << p.at("name").get<std::string>() << " = " << scalar_text(p.at("value")) << " "
        << p.at("unit").get<std::string>() << "\n      " << p.at("where").get<std::string>()
        << "\n";
    }
    Json rest = json_without(r, {"mapping", "contact_law", "parameters", "notes"});
    t << render_table(rest);
    t << "notes:\n";
    for (const Json& n : r.at("notes")) t << "  - " << n.get<std::string>() << "\n";
  }
  return t.str();
}

// The engine and variant of "ENGINE[:VARIANT]".
std::pair<std::string, std::string> split_engine(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return {text, ""};
  return {text.substr(0, colon), text.substr(colon + 1)};
}

std::vector<eng::ContactMapping> mappings_of(const std::string& m) {
  if (m == "both") return {eng::ContactMapping::textbook, eng::ContactMapping::matched};
  if (m == "textbook" || m == "matched") return {eng::parse_contact_mapping(m)};
  throw InvalidParameter("--mapping", "'" + m + "'", "textbook | matched | both");
}

// Applies --scene then --set, then the explicit options.
eng::RecipeRequest build_request(const RecipeOptions& o) {
  std::optional<double> K, eta, M, h, mu;
  if (!o.scene_file.empty()) {
    const Scene s = read_scene_file(o.scene_file);
    K = s.contact_stiffness;
    eta = s.contact_damping;
    M = s.mass;
    mu = s.friction;
  }
  for (const std::string& set : o.sets) {
    const auto eq = set.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == set.size()) {
      throw InvalidParameter("--set", "'" + set + "'",
                             "KEY=VALUE with KEY one of stiffness, "
                             "damping_ratio, mass, step, friction");
    }
    std::string key = set.substr(0, eq);
    for (char& c : key) c = c == '-' ? '_' : c;
    const std::string text = set.substr(eq + 1);
    double value = 0.0;
    std::size_t used = 0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size()) {
      throw InvalidParameter("--set " + key, "'" + text + "'", "a number");
    }
    if (key == "stiffness")
      K = value;
    else if (key == "damping_ratio")
      eta = value;
    else if (key == "mass")
      M = value;
    else if (key == "step")
      h = value;
    else if (key == "friction")
      mu = value;
    else
      throw InvalidParameter("--set", "'" + key + "'",
                             "stiffness | damping_ratio | mass | step | friction");
  }
  if (o.stiffness) K = o.stiffness;
  if (o.damping_ratio) eta = o.damping_ratio;
  if (o.mass) M = o.mass;
  if (o.step) h = o.step;
  if (o.friction) mu = o.friction;
  auto need = [](const std::optional<double>& v, const char* option, const char* range) {
    if (!v) throw InvalidParameter(option, "missing", std::string(range) + " (required)");
    return *v;
  };
  eng::RecipeRequest q;
  q.stiffness = need(K, "--stiffness", "(0, inf) N/m");
  q.damping_ratio = need(eta, "--damping-ratio", "[0, 1)");
  q.effective_mass = need(M, "--mass", "(0, inf) kg, the contact's effective mass");
  q.time_step = need(h, "--step", "(0, inf) s");
  q.friction = mu.value_or(0.0);
  // The option names, not the struct's, in the messages.
  auto check = [](double v, const char* option, double lo, double hi, bool lo_closed,
                  bool hi_closed, const char* unit) {
    try {
      require_in_range(option, v, lo, hi, lo_closed, hi_closed);
    } catch (const InvalidParameter& e) {
      throw InvalidParameter(option, v, e.valid_range() + unit);
    }
  };
  const double inf = INFINITY;
  check(q.stiffness, "--stiffness", 0.0, inf, false, false, " N/m");
  check(q.damping_ratio, "--damping-ratio", 0.0, 1.0, true, false, "");
  check(q.effective_mass, "--mass", 0.0, inf, false, false, " kg");
  check(q.time_step, "--step", 0.0, inf, false, false, " s");
  check(q.friction, "--friction", 0.0, inf, true, false, "");
  eng::validate(q);
  return q;
}

// The recipes of one engine for one request: one per mapping (one only when the mapping does not
// apply to the engine). Throws InvalidParameter where a mapping does not exist.
Json recipes_for(const eng::Registry& registry, const std::string& engine_text,
                 eng::RecipeRequest q, const std::vector<eng::ContactMapping>& mappings,
                 bool measure, bool search_usable) {
  const auto [name, variant] = split_engine(engine_text);
  eng::EnginePtr engine = registry.create(name);  // throws InvalidParameter for an unknown one
  q.variant = variant;
  engine->info().variant(variant);  // throws InvalidParameter naming the accepted variants
  Json out;
  out["engine"] = name;
  out["variant"] = engine->info().variant(variant).name;
  out["engine_version"] = engine->info().version;
  Json req;
  set_number(req, "stiffness_N_per_m", q.stiffness);
  set_number(req, "damping_ratio", q.damping_ratio);
  set_number(req, "effective_mass_kg", q.effective_mass);
  set_number(req, "step_s", q.time_step);
  set_number(req, "step_over_T", q.time_step / eng::contact_time_scale(q));
  set_number(req, "T_s", eng::contact_time_scale(q));
  set_number(req, "friction", q.friction);
  req["effective_mass_note"] = eng::effective_mass_note();
  out["request"] = req;
  Json list = Json::array();
  Json refused = Json::array();
  std::string last_refusal;
  for (eng::ContactMapping m : mappings) {
    q.mapping = m;
    eng::Recipe r;
    try {
      r = engine->recipe(q);
    } catch (const eng::UnsupportedFeature& e) {
      // With several mappings asked for, one the engine does not have (Simbody's textbook) is
      // reported beside the others; asked for alone, or with none left, it is an error.
      if (mappings.size() > 1) {
        Json rj;
        rj["mapping"] = eng::to_string(m);
        rj["reason"] = e.what();
        refused.push_back(rj);
        last_refusal = e.what();
        continue;
      }
      throw InvalidParameter("--engine", "'" + engine_text + "'",
                             std::string("an engine with a contact recipe: ") + e.what());
    } catch (const InvalidParameter& e) {
      throw InvalidParameter(e.parameter(), e.value(),
                             e.valid_range() + " [" + eng::to_string(m) + " mapping]");
    }
    eng::complete_recipe(engine->info(), q, r);
    if (measure) {
      // Where the mapping does not apply (rigid, exact, the engine's defaults) the engine is
      // measured at the settings' default mapping, which every engine accepts.
      eng::RecipeRequest mq = q;
      if (!r.mapping_applies) mq.mapping = eng::EngineSettings{}.mapping;
      r.measured = eng::measure_recipe(*engine, mq, search_usable && r.mapping_applies);
    }
    list.push_back(recipe_json(r, q));
    if (!r.mapping_applies) break;  // the same recipe for every mapping
  }
  if (list.empty()) {
    throw InvalidParameter("--engine", "'" + engine_text + "'",
                           "an engine with a contact recipe: " + last_refusal);
  }
  out["recipes"] = list;
  if (!refused.empty()) out["mappings_refused"] = refused;
  return out;
}

// The sections of docs/recipes.md: every engine plugin the registry found, in its order; of each,
// the default variant, the variants the default suite also runs (Capabilities::in_default_suite),
// and those whose contact law differs from the default's or that keep the engine's own defaults.
std::vector<std::string> docs_engines(const eng::Registry& registry) {
  std::vector<std::string> out;
  for (const std::string& name : registry.engine_names()) {
    const eng::EngineInfo info = registry.info(name);
    if (info.variants.empty()) {
      out.push_back(name);
      continue;
    }
    const eng::Capabilities& first = info.variants.front().capabilities;
    for (std::size_t i = 0; i < info.variants.size(); ++i) {
      const eng::VariantInfo& v = info.variants[i];
      const bool listed = i == 0 || v.capabilities.in_default_suite ||
                          v.capabilities.engine_defaults ||
                          v.capabilities.contact_law != first.contact_law;
      if (listed) out.push_back(i == 0 ? name : name + ":" + v.name);
    }
  }
  return out;
}

// docs/recipes.md: for each engine of the table, K x eta x h x mapping at M_eff = 1 kg.
int table_for_docs() {
  const eng::Registry registry = eng::Registry::discover();
  const std::vector<std::string> engines = docs_engines(registry);
  const std::vector<double> stiffnesses = {1.0e4, 1.0e6};
  const std::vector<double> etas = {0.1, 0.4};
  const std::vector<double> steps_per_T = {20.0, 50.0};
  std::ostringstream md;
  md << "# Contact recipes\n\n"
     << "Generated by `whirlbench recipe --table-for-docs` (checked by the test "
        "`bench_test_recipe`); do not edit by hand. One section per engine plugin found (its "
        "default variant, the variants the default suite also runs, and those with another "
        "contact law or the engine's own defaults). Effective mass M_eff = 1 kg (for two bodies "
        "1/M_eff = 1/m1 + 1/m2 along the normal), friction 0, T = pi sqrt(M_eff/K). "
        "\"error\" is the restitution measured through the engine on the bench's restitution "
        "scenario (normal impact on the bore wall, u- = 0.5 r|omega|, mean over 8 onset phases, "
        "kappa = 1e4) divided by the exact integrator's, minus 1; \"u-\" that scenario's impact "
        "speed (it scales with omegaB = sqrt(K/(M_eff kappa)), so a rigid engine's restitution "
        "threshold shows in the rows of small K); \"steps\" the measured contact duration in "
        "steps. The restitution to expect, X(eta) of eq 7 (corrected), and the "
        "classic exp(-pi eta/sqrt(1 - eta^2)) of a release at zero penetration:";
  for (double eta : etas) {
    md << " eta " << g(eta) << ": X " << g(restitution_coefficient(eta), 4) << ", classic "
       << g(restitution_at_zero_penetration(eta), 4) << ";";
  }
  md << " the largest usable step (restitution error within 10 %) with "
        "`whirlbench recipe`. Where each parameter goes, and the notes summarised under each "
        "section: `whirlbench recipe --engine E ... --format table`.\n";
  for (const std::string& e : engines) {
    md << "\n## " << e << "\n\n";
    std::ostringstream rows;
    std::vector<std::string> notes;
    std::string refusals;
    for (double K : stiffnesses) {
      for (double eta : etas) {
        for (double n : steps_per_T) {
          eng::RecipeRequest q;
          q.stiffness = K;
          q.damping_ratio = eta;
          q.effective_mass = 1.0;
          q.time_step = eng::contact_time_scale(q) / n;  // T = pi sqrt(M/K) needs K, M only
          Json j;
          try {
            j = recipes_for(registry, e, q,
                            {eng::ContactMapping::textbook, eng::ContactMapping::matched}, true,
                            false);
          } catch (const InvalidParameter& ex) {
            refusals = ex.what();  // no recipe at all (the same for every request)
            continue;
          }
          if (j.contains("mappings_refused") && refusals.empty()) {
            for (const Json& f : j.at("mappings_refused")) {
              refusals += "no " + f.at("mapping").get<std::string>() +
                          " recipe: " + f.at("reason").get<std::string>() + "\n";
            }
          }
          if (notes.empty()) {  // the first request's last recipe: matched where it applies
            for (const Json& note : j.at("recipes").back().at("notes")) {
              const std::string text = note.get<std::string>();
              if (text != eng::effective_mass_note()) notes.push_back(text);
            }
          }
          for (const Json& r : j.at("recipes")) {
            std::string params;
            for (const Json& p : r.at("parameters")) {
              if (p.at("value").is_null()) continue;
              const std::string& pn = p.at("name").get_ref<const std::string&>();
              // The friction and the fixed zero-valued switches are the same in every row.
              if (pn == "friction" || pn == "mu" || pn == "friction_coeff" || pn == "margin" ||
                  pn == "contact_processing_threshold" || pn == "solimp[1]")
                continue;
              if (p.at("value").get<double>() == 0.0) continue;
              params += (params.empty() ? "" : ", ") + pn + " " + g(p.at("value").get<double>(), 5);
            }
            const Json& m = r.at("measured");
            const std::string err =
                m.at("restitution_error").is_null()
                    ? "-"
                    : g(100.0 * m.at("restitution_error").get<double>(), 3) + " %";
            const std::string steps =
                m.at("contact_steps").is_null() ? "-" : g(m.at("contact_steps").get<double>(), 3);
            // u- of the bench's scenario: 0.5 r |omega| = 0.5 r omega_bar omegaB (recipe.cpp).
            const std::string& scene = m.at("scene").get_ref<const std::string&>();
            const auto at = scene.find("u- = 0.5 r|omega| = ");
            const std::string u = at == std::string::npos
                                      ? "-"
                                      : scene.substr(at + 20, scene.find(' ', at + 20) - (at + 20));
            rows << "| " << g(K) << " | " << g(eta) << " | "
                 << "T/" << g(n) << " = " << g(q.time_step, 4) << " s | " << u << " | "
                 << r.at("mapping").get<std::string>() << " | " << params << " | " << err << " | "
                 << steps << " |\n";
          }
        }
      }
    }
    if (rows.str().empty()) {
      md << "No recipe: " << refusals << "\n";
      continue;
    }
    md << "| K (N/m) | eta | h | u- (m/s) | mapping | parameters | error | steps |\n"
       << "|---|---|---|---|---|---|---|---|\n"
       << rows.str();
    if (!refusals.empty()) md << "\n" << refusals;
    if (!notes.empty()) {
      md << "\nNotes (the recipe of the first row's K, eta and h, matched where it applies):\n\n";
      for (const std::string& note : notes) md << "- " << note << "\n";
    }
  }
  std::cout << md.str() << std::flush;
  return kExitOk;
}

int recipe_command(const RecipeOptions& o) {
  if (o.format != "json" && o.format != "table") {
    throw InvalidParameter("--format", "'" + o.format + "'", "json | table");
  }
  if (o.table_for_docs) return table_for_docs();
  if (o.engine.empty()) {
    throw InvalidParameter("--engine", "missing", "ENGINE[:VARIANT] (see `whirlbench engines`)");
  }
  const auto mappings = mappings_of(o.mapping);
  const eng::RecipeRequest q = build_request(o);  // every value checked before an engine loads
  const eng::Registry registry = eng::Registry::discover();
  const Json out = recipes_for(registry, o.engine, q, mappings, !o.no_measure, true);
  if (o.format == "table") {
    std::cout << recipe_table(out) << std::flush;
  } else {
    print_json(out, std::cout);
  }
  return kExitOk;
}

}  // namespace

void register_recipe_commands(CLI::App& app, Action& action) {
  auto o = std::make_shared<RecipeOptions>();
  CLI::App* sub = app.add_subcommand(
      "recipe",
      "The native contact parameters that make an engine's contact a Kelvin-Voigt wall (K, eta) "
      "for a contact of effective mass M at step h, and what the bench measured for them");
  sub->add_option("--engine", o->engine, "ENGINE[:VARIANT] (see `whirlbench engines`)");
  // The contact's numbers, each also a --set KEY.
  const struct {
    const char* option;
    std::optional<double> RecipeOptions::*value;
    const char* help;
  } numbers[] = {
      {"--stiffness", &RecipeOptions::stiffness, "K (N/m), > 0"},
      {"--damping-ratio", &RecipeOptions::damping_ratio, "eta = c / (2 sqrt(K M)), in [0, 1)"},
      {"--mass", &RecipeOptions::mass,
       "the contact's effective mass M (kg), > 0: for two bodies 1/M = 1/m1 + 1/m2 along the "
       "normal"},
      {"--step", &RecipeOptions::step, "h (s), > 0"},
  };
  for (const auto& n : numbers) sub->add_option(n.option, (*o).*n.value, n.help);
  sub->add_option("--mapping", o->mapping, "textbook | matched | both (default)");
  sub->add_option("--friction", o->friction, "mu, >= 0 (default 0; > 0 also measures sticking)");
  sub->add_option("--scene", o->scene_file,
                  "scene file (TOML, SI): contact_stiffness, contact_damping, mass, friction");
  sub->add_option("--set", o->sets, "KEY=VALUE (stiffness, damping_ratio, mass, step, friction)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  sub->add_option("--format", o->format, "json (default) | table");
  sub->add_flag("--no-measure", o->no_measure, "print the recipe without running the engine");
  sub->add_flag("--table-for-docs", o->table_for_docs, "print docs/recipes.md (Markdown)");
  sub->callback([sub, o, &action] {
    refuse_empty_values(*sub);
    action = [o] { return recipe_command(*o); };
  });
}

}  // namespace whirlbench::cli
