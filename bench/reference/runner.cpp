#include "reference/runner.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <utility>

#include "common/bad_input.hpp"
#include "common/scene_io.hpp"
#include "common/table.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::cli::reference {

// --- ranges and parameters ---------------------------------------------------------------------

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool ok_lo = lo_closed ? x >= lo : x > lo;
  const bool ok_hi = hi_closed ? x <= hi : x < hi;
  return ok_lo && ok_hi;
}

std::string Range::text() const {
  auto bound = [](double b) {
    if (std::isinf(b)) return std::string(b > 0 ? "inf" : "-inf");
    return fmt::format("{}", b);
  };
  return std::string(lo_closed && !std::isinf(lo) ? "[" : "(") + bound(lo) + ", " + bound(hi) +
         (hi_closed && !std::isinf(hi) ? "]" : ")") + ", finite";
}

Range any_finite() {
  return Range{};
}
Range at_least(double lo) {
  return Range{lo, std::numeric_limits<double>::infinity(), true, false};
}
Range above(double lo) {
  return Range{lo, std::numeric_limits<double>::infinity(), false, false};
}
Range unit_interval_open() {
  return Range{0.0, 1.0, true, false};
}

std::string Param::key() const {
  std::string k = option;
  for (char& c : k) {
    if (c == '-') c = '_';
  }
  return k;
}

Param real_option(std::string option, std::string help, Range range) {
  Param p;
  p.option = std::move(option);
  p.kind = Kind::real;
  p.help = std::move(help);
  p.range = range;
  return p;
}
Param real_option(std::string option, std::string help, Range range, double default_value) {
  Param p = real_option(std::move(option), std::move(help), range);
  p.default_value = Json(default_value);
  return p;
}
Param optional_real_option(std::string option, std::string help, Range range) {
  Param p = real_option(std::move(option), std::move(help), range);
  p.required = false;
  return p;
}
Param integer_option(std::string option, std::string help, Range range, long long default_value) {
  Param p = real_option(std::move(option), std::move(help), range);
  p.kind = Kind::integer;
  p.default_value = Json(default_value);
  return p;
}
Param flag_option(std::string option, std::string help) {
  Param p = real_option(std::move(option), std::move(help));
  p.kind = Kind::flag;
  p.required = false;
  return p;
}
Param text_option(std::string option, std::string help, std::vector<std::string> choices,
                  std::string default_value) {
  Param p = real_option(std::move(option), std::move(help));
  p.kind = Kind::text;
  p.choices = std::move(choices);
  if (!default_value.empty()) p.default_value = Json(default_value);
  return p;
}

Param mu_param() {
  // At most 100: a Coulomb coefficient (steel on rock is below 1); beyond, mu times a contact
  // force overflows long before it means anything.
  Param p = real_option("mu", "Coulomb friction coefficient mu (eqs 4-5), at most 100",
                        Range{0.0, 100.0, true, true});
  p.from_scene = [](const Scene& s) { return s.friction; };
  p.scene_field = "friction";
  return p;
}
Param eta_param() {
  Param p = real_option("eta", "contact damping ratio eta (eq 3)", unit_interval_open());
  p.from_scene = [](const Scene& s) { return s.contact_damping; };
  p.scene_field = "contact_damping";
  return p;
}
Param xi_param() {
  Param p = real_option("xi", "bending-mode damping ratio xi (eqs 1-2)", unit_interval_open());
  p.from_scene = [](const Scene& s) { return s.bending_damping; };
  p.scene_field = "bending_damping";
  return p;
}
Param omega_bar_param() {
  // At most 1e4: the paper's spins are 1 to 10; beyond, the speeds (omega_bar squared) overflow
  // the integrator's error control.
  Param p =
      real_option("omega-bar", "scaled spin omega_bar = r |omega| / ((R - r) omegaB), at most 1e4",
                  Range{0.0, 1.0e4, false, true});
  p.from_scene = [](const Scene& s) { return s.omega_bar(); };
  p.scene_field = "disk_radius |spin| / ((bore_radius - disk_radius) bending_frequency)";
  return p;
}
Param kappa_param() {
  // At most 1e12: a contact a million times stiffer than the bending mode (the bench's [scene]
  // allows 1e8).
  Param p = real_option("kappa", "scaled contact stiffness kappa = K / (M omegaB^2), at most 1e12",
                        Range{0.0, 1.0e12, false, true});
  p.from_scene = [](const Scene& s) { return s.kappa(); };
  p.scene_field = "contact_stiffness / (mass bending_frequency^2)";
  return p;
}

Param method_param(std::string help) {
  return text_option("method", std::move(help), {"exact", "appendix-b", "appendix-b-printed"},
                     "exact");
}

FlightMethod flight_method(const Point& point) {
  // The option's choices are FlightMethod's names, so every value parses.
  return parse_flight_method(point.text("method")).value();
}

// --- points ------------------------------------------------------------------------------------

namespace {

const Json& value_of(const Json& values, const std::string& key) {
  auto it = values.find(key);
  if (it == values.end()) throw std::logic_error("reference: no value for '" + key + "'");
  return *it;
}

std::string option_name(const Param& p) {
  return "--" + p.option;
}

std::string expected_text(const Param& p) {
  switch (p.kind) {
    case Kind::real:
      return p.range.text();
    case Kind::integer:
      return p.range.text() + ", an integer";
    case Kind::flag:
      return "true or false (a flag)";
    case Kind::text: {
      if (p.choices.empty()) return "a text";
      std::string s;
      for (const auto& c : p.choices) s += (s.empty() ? "" : " | ") + c;
      return s;
    }
  }
  return "";
}

Json checked_number(const Param& p, double x, const std::string& shown) {
  if (x == 0.0) x = 0.0;  // -0 is 0 (a signed zero would flip signs, e.g. a contact duration)
  if (p.kind == Kind::integer) {
    if (!(std::abs(x) < 9.0e15) || std::floor(x) != x) {
      throw InvalidParameter(option_name(p), shown, expected_text(p));
    }
    if (!p.range.contains(x)) throw InvalidParameter(option_name(p), shown, expected_text(p));
    return Json(static_cast<long long>(x));
  }
  if (!p.range.contains(x)) throw InvalidParameter(option_name(p), shown, expected_text(p));
  return Json(x);
}

// The value of a command-line option or a --grid list item, from its text.
Json parse_text(const Param& p, const std::string& text) {
  switch (p.kind) {
    case Kind::real:
    case Kind::integer: {
      const char* begin = text.c_str();
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(begin, &end);
      if (text.empty() || end != begin + text.size() ||
          std::isspace(static_cast<unsigned char>(text[0]))) {
        throw InvalidParameter(option_name(p), "'" + text + "'", expected_text(p));
      }
      return checked_number(p, x, text);
    }
    case Kind::flag:
      if (text == "true" || text == "1") return Json(true);
      if (text == "false" || text == "0") return Json(false);
      throw InvalidParameter(option_name(p), "'" + text + "'", expected_text(p));
    case Kind::text:
      if (!p.choices.empty() &&
          std::find(p.choices.begin(), p.choices.end(), text) == p.choices.end()) {
        throw InvalidParameter(option_name(p), "'" + text + "'", expected_text(p));
      }
      return Json(text);
  }
  return Json();
}

// The value of a --batch line's key.
Json parse_json_value(const Param& p, const Json& v) {
  switch (p.kind) {
    case Kind::real:
    case Kind::integer:
      if (!v.is_number()) throw InvalidParameter(option_name(p), v.dump(), expected_text(p));
      return checked_number(p, v.get<double>(), v.dump());
    case Kind::flag:
      if (!v.is_boolean()) throw InvalidParameter(option_name(p), v.dump(), expected_text(p));
      return v;
    case Kind::text:
      if (!v.is_string()) throw InvalidParameter(option_name(p), v.dump(), expected_text(p));
      return parse_text(p, v.get<std::string>());
  }
  return Json();
}

std::string normalise_key(std::string key) {
  while (!key.empty() && key.front() == '-') key.erase(key.begin());
  for (char& c : key) {
    if (c == '-') c = '_';
  }
  return key;
}

}  // namespace

double Point::real(const std::string& key) const {
  return value_of(values_, key).get<double>();
}
long long Point::integer(const std::string& key) const {
  return value_of(values_, key).get<long long>();
}
bool Point::flag(const std::string& key) const {
  auto it = values_.find(key);
  return it != values_.end() && it->get<bool>();
}
std::string Point::text(const std::string& key) const {
  return value_of(values_, key).get<std::string>();
}
void Point::set(const std::string& key, Json value, const std::string& source) {
  values_[key] = std::move(value);
  sources_[key] = source;
}

// --- commands ----------------------------------------------------------------------------------

namespace {

struct CommandState {
  CommandSpec spec;
  std::vector<std::string> raw;  // one per param: the option's text
  std::vector<bool> flag_values;
  std::vector<CLI::Option*> options;
  std::string scene_path;
  std::string format = "json";
  std::vector<std::string> grid;
  bool batch = false;
  std::optional<Scene> scene;

  const Param* find(const std::string& key) const {
    for (const auto& p : spec.params) {
      if (p.key() == key) return &p;
    }
    return nullptr;
  }
  bool given(std::size_t i) const { return options[i]->count() > 0; }

  std::string valid_keys() const {
    std::string s;
    for (const auto& p : spec.params) s += (s.empty() ? "" : ", ") + p.key();
    return s;
  }
};

}  // namespace

class PointResolver {
 public:
  explicit PointResolver(const CommandState& state) : state_(state) {}

  // overrides: the point's own values (already typed), labelled with `source`.
  Point resolve(const Json& overrides, const std::string& source) const {
    Point point;
    point.scene_ = state_.scene ? &*state_.scene : nullptr;
    const auto& params = state_.spec.params;
    for (std::size_t i = 0; i < params.size(); ++i) {
      const Param& p = params[i];
      const std::string key = p.key();
      if (overrides.contains(key)) {
        point.set(key, overrides.at(key), source);
      } else if (state_.given(i)) {
        point.set(key,
                  p.kind == Kind::flag ? Json(static_cast<bool>(state_.flag_values[i]))
                                       : parse_text(p, state_.raw[i]),
                  "option");
      } else if (state_.scene && p.from_scene) {
        const double x = p.from_scene(*state_.scene);
        point.set(key, checked_number(p, x, fmt::format("{} (from the scene)", x)), "scene");
      } else if (p.default_value) {
        point.set(key, *p.default_value, "default");
      } else if (p.kind == Kind::flag) {
        point.set(key, Json(false), "default");
      } else if (p.required) {
        throw BadInput("option " + option_name(p) + " is required (valid range " +
                       expected_text(p) + ")" +
                       (p.from_scene ? "; give it, or a --scene file that supplies it" : ""));
      }
    }
    if (state_.spec.check) state_.spec.check(point);
    return point;
  }

 private:
  const CommandState& state_;
};

namespace {

Json error_object(const std::exception& e) {
  Json j = Json::object();
  j["error"] = one_line(e.what());
  if (const auto* ip = dynamic_cast<const InvalidParameter*>(&e)) {
    j["parameter"] = ip->parameter();
    j["value"] = ip->value();
    j["valid_range"] = ip->valid_range();
  }
  return j;
}

void emit(const CommandState& state, const Json& row, std::vector<Json>& table_rows) {
  if (state.format == "table") {
    table_rows.push_back(row);
  } else {
    print_json_line(row, std::cout);
  }
}

int run_single(const CommandState& state) {
  PointResolver resolver(state);
  const Point point = resolver.resolve(Json::object(), "");
  // Everything is computed before anything is printed: a refusal leaves stdout empty.
  Json result = state.spec.compute(point);
  Json units = state.spec.units;
  if (const auto added = result.find("units"); added != result.end()) {
    units.update(*added);
    result.erase(added);
  }
  Json out = Json::object();
  out["command"] = "reference " + state.spec.name;
  for (auto it = result.begin(); it != result.end(); ++it) out[it.key()] = *it;
  out["units"] = units;
  out["input"] = point.values();
  out["input_source"] = point.sources();
  if (state.scene) {
    Json scene = scene_to_json(*state.scene);
    scene["file"] = state.scene_path;
    out["scene"] = scene;
  }
  if (state.format == "table") {
    std::cout << render_table(out);
    std::cout.flush();
  } else {
    print_json(out, std::cout);
  }
  return kExitOk;
}

struct GridAxis {
  std::string key;
  std::vector<Json> values;
};

std::vector<GridAxis> parse_grid(const CommandState& state) {
  std::vector<GridAxis> axes;
  for (const auto& spec : state.grid) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) {
      throw BadInput("--grid '" + spec + "': expected KEY=LO:HI:N or KEY=A,B,...");
    }
    const std::string key = normalise_key(spec.substr(0, eq));
    const std::string body = spec.substr(eq + 1);
    const Param* p = state.find(key);
    if (!p) {
      throw BadInput("--grid '" + spec + "': unknown parameter '" + key + "' for reference " +
                     state.spec.name + " (valid: " + state.valid_keys() + ")");
    }
    if (p->output_file) {
      throw BadInput("--grid '" + spec + "': " + option_name(*p) +
                     " names an output file and "
                     "cannot vary over a grid");
    }
    for (const auto& a : axes) {
      if (a.key == key) throw BadInput("--grid: parameter '" + key + "' given twice");
    }
    for (std::size_t i = 0; i < state.spec.params.size(); ++i) {
      if (state.spec.params[i].key() == key && state.given(i)) {
        throw BadInput("--grid '" + spec + "': " + option_name(*p) +
                       " is also given as an option; give it once");
      }
    }
    GridAxis axis{key, {}};
    const auto colon = body.find(':');
    if (colon != std::string::npos) {
      if (p->kind != Kind::real && p->kind != Kind::integer) {
        throw BadInput("--grid '" + spec + "': LO:HI:N needs a numeric parameter; list the values");
      }
      const auto colon2 = body.find(':', colon + 1);
      if (colon2 == std::string::npos || body.find(':', colon2 + 1) != std::string::npos) {
        throw BadInput("--grid '" + spec + "': expected KEY=LO:HI:N");
      }
      auto number = [&](const std::string& text, const char* what) {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x)) {
          throw BadInput("--grid '" + spec + "': " + what + " '" + text +
                         "' is not a finite number");
        }
        return x;
      };
      const double lo = number(body.substr(0, colon), "LO");
      const double hi = number(body.substr(colon + 1, colon2 - colon - 1), "HI");
      const double n = number(body.substr(colon2 + 1), "N");
      if (!(n >= 1.0) || std::floor(n) != n || n > 1.0e6) {
        throw BadInput("--grid '" + spec + "': N = " + body.substr(colon2 + 1) +
                       " must be an integer in [1, 1e6]");
      }
      const auto count = static_cast<long long>(n);
      for (long long i = 0; i < count; ++i) {
        // The last point is HI exactly, not LO + (HI - LO) rounded.
        const double x = count == 1       ? lo
                         : i == count - 1 ? hi
                                          : lo + (hi - lo) * static_cast<double>(i) /
                                                     static_cast<double>(count - 1);
        axis.values.push_back(checked_number(*p, x, fmt::format("{}", x)));
      }
    } else {
      std::size_t start = 0;
      while (true) {
        const auto comma = body.find(',', start);
        const std::string item =
            body.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        axis.values.push_back(parse_text(*p, item));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    axes.push_back(std::move(axis));
  }
  double total = 1.0;
  for (const auto& a : axes) total *= static_cast<double>(a.values.size());
  if (total > static_cast<double>(state.spec.max_points)) {
    throw InvalidParameter(
        "--grid", fmt::format("{:g} points", total),
        fmt::format("at most {:g} points for reference {} (output under about "
                    "1 GB); split the grid",
                    static_cast<double>(state.spec.max_points), state.spec.name));
  }
  return axes;
}

// The summed work of the batch forms' points (CommandSpec::work), refused beyond work_limit.
class WorkBudget {
 public:
  explicit WorkBudget(const CommandSpec& spec) : spec_(spec) {}
  void add(const Point& point) {
    if (!spec_.work) return;
    total_ += spec_.work(point);
  }
  void check(const char* form) const {
    if (spec_.work && total_ > spec_.work_limit) {
      throw InvalidParameter(std::string(form) + ": " + spec_.work_name,
                             fmt::format("{:g}", total_),
                             fmt::format("at most {:g} (about an hour of work); split the {}",
                                         spec_.work_limit, form + 2));
    }
  }

 private:
  const CommandSpec& spec_;
  double total_ = 0.0;
};

int run_grid(const CommandState& state) {
  for (std::size_t i = 0; i < state.spec.params.size(); ++i) {
    if (state.spec.params[i].output_file && state.given(i)) {
      throw BadInput("--grid: " + option_name(state.spec.params[i]) +
                     " writes one file and cannot be combined with a grid");
    }
  }
  const auto axes = parse_grid(state);
  PointResolver resolver(state);
  auto for_each_point = [&](auto&& body) {
    std::vector<std::size_t> index(axes.size(), 0);
    for (long long n = 0;; ++n) {
      Json overrides = Json::object();
      for (std::size_t a = 0; a < axes.size(); ++a)
        overrides[axes[a].key] = axes[a].values[index[a]];
      body(n, overrides);
      std::size_t a = axes.size();
      while (a > 0) {
        --a;
        if (++index[a] < axes[a].values.size()) break;
        index[a] = 0;
        if (a == 0) return;
      }
      if (axes.empty()) return;
    }
  };
  // Pass 1: every point's parameters are checked before anything is printed.
  WorkBudget budget(state.spec);
  for_each_point(
      [&](long long, const Json& overrides) { budget.add(resolver.resolve(overrides, "grid")); });
  budget.check("--grid");
  // Pass 2: compute and print.
  long long failures = 0;
  std::string first_failure;
  std::vector<Json> rows;
  for_each_point([&](long long n, const Json& overrides) {
    Json row = Json::object();
    row["point"] = n;
    const Point point = resolver.resolve(overrides, "grid");
    try {
      Json result = state.spec.compute(point);
      result.erase("units");  // stated once in the single form's output, not on every line
      for (auto it = result.begin(); it != result.end(); ++it) row[it.key()] = *it;
    } catch (const InvalidParameter& e) {
      Json err = error_object(e);
      for (auto it = err.begin(); it != err.end(); ++it) row[it.key()] = *it;
      if (failures++ == 0) first_failure = fmt::format("point {}: {}", n, one_line(e.what()));
    }
    row["input"] = point.values();
    emit(state, row, rows);
  });
  if (state.format == "table") std::cout << render_rows(rows) << std::flush;
  if (failures > 0) {
    std::cerr << "whirlbench: reference " << state.spec.name << " --grid: " << failures
              << " point(s) refused (first: " << first_failure << ")\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

std::vector<std::string> read_batch_input(std::istream& in, long long max_lines) {
  std::string all;
  char buf[65536];
  while (in) {
    in.read(buf, sizeof buf);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (all.size() + got > kMaxBatchInputBytes) {
      throw InvalidParameter("--batch input", "more than 64 MiB",
                             "at most 64 MiB (67108864 bytes) on stdin; split the batch");
    }
    all.append(buf, got);
  }
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < all.size()) {
    auto nl = all.find('\n', start);
    if (nl == std::string::npos) nl = all.size();
    if (nl - start > kMaxBatchLineBytes) {
      throw InvalidParameter(fmt::format("--batch line {}", lines.size() + 1),
                             fmt::format("{} bytes", nl - start),
                             "at most 65536 bytes a line (an object of option values)");
    }
    if (static_cast<long long>(lines.size()) >= max_lines) {
      throw InvalidParameter("--batch input", fmt::format("more than {} lines", max_lines),
                             fmt::format("at most {} lines (output under about 1 GB); split the "
                                         "batch",
                                         max_lines));
    }
    lines.push_back(all.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

namespace {

int run_batch(const CommandState& state) {
  for (std::size_t i = 0; i < state.spec.params.size(); ++i) {
    if (state.spec.params[i].output_file && state.given(i)) {
      throw BadInput("--batch: " + option_name(state.spec.params[i]) +
                     " writes one file; give it per line instead (\"" + state.spec.params[i].key() +
                     "\": \"FILE\")");
    }
  }
  // The whole input is read (bounded) and every line resolved before the first is computed:
  // a bound beyond its limit refuses the batch with nothing on stdout.
  const std::vector<std::string> input_lines = read_batch_input(std::cin, state.spec.max_points);
  PointResolver resolver(state);
  struct Line {
    long long number = 0;
    std::optional<Point> point;
    std::optional<Json> error;
  };
  std::vector<Line> parsed;
  long long lines = 0, failures = 0;
  std::string first_failure;
  WorkBudget budget(state.spec);
  for (std::size_t k = 0; k < input_lines.size(); ++k) {
    const std::string& line = input_lines[k];
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ++lines;
    Line entry;
    entry.number = static_cast<long long>(k) + 1;
    try {
      Json input;
      try {
        input = Json::parse(line);
      } catch (const Json::parse_error& e) {
        throw BadInput(std::string("not a JSON object: ") + e.what());
      }
      if (!input.is_object()) throw BadInput("not a JSON object: " + line);
      Json overrides = Json::object();
      for (auto it = input.begin(); it != input.end(); ++it) {
        const std::string key = normalise_key(it.key());
        const Param* p = state.find(key);
        if (!p) {
          throw BadInput("unknown parameter '" + it.key() + "' for reference " + state.spec.name +
                         " (valid: " + state.valid_keys() + ")");
        }
        overrides[key] = parse_json_value(*p, *it);
      }
      entry.point = resolver.resolve(overrides, "batch");
      budget.add(*entry.point);
    } catch (const std::exception& e) {
      entry.error = error_object(e);
      if (failures++ == 0)
        first_failure = fmt::format("line {}: {}", entry.number, one_line(e.what()));
    }
    parsed.push_back(std::move(entry));
  }
  budget.check("--batch");
  std::vector<Json> rows;
  for (const Line& entry : parsed) {
    Json row = Json::object();
    row["line"] = entry.number;
    if (entry.point) {
      try {
        Json result = state.spec.compute(*entry.point);
        result.erase("units");  // stated once in the single form's output, not on every line
        for (auto it = result.begin(); it != result.end(); ++it) row[it.key()] = *it;
        row["input"] = entry.point->values();
      } catch (const std::exception& e) {
        // Whatever goes wrong with one line (a number JSON cannot hold, a computation the
        // library refuses, a math domain error) is that line's error record; the batch goes on.
        Json err = error_object(e);
        for (auto it = err.begin(); it != err.end(); ++it) row[it.key()] = *it;
        if (failures++ == 0)
          first_failure = fmt::format("line {}: {}", entry.number, one_line(e.what()));
      }
    } else {
      for (auto it = entry.error->begin(); it != entry.error->end(); ++it) row[it.key()] = *it;
    }
    emit(state, row, rows);
  }
  if (state.format == "table") std::cout << render_rows(rows) << std::flush;
  if (failures > 0) {
    std::cerr << "whirlbench: reference " << state.spec.name << " --batch: " << failures << " of "
              << lines << " line(s) refused (first: " << first_failure << ")\n";
    return kExitBadInput;
  }
  return kExitOk;
}

int run(CommandState& state) {
  if (state.format != "json" && state.format != "table") {
    throw InvalidParameter("--format", "'" + state.format + "'", "json | table");
  }
  if (!state.grid.empty() && state.batch) {
    throw BadInput("--grid and --batch cannot be combined (give the grid's points as batch lines)");
  }
  if (!state.scene_path.empty()) state.scene = read_scene_file(state.scene_path);
  if (!state.grid.empty()) return run_grid(state);
  if (state.batch) return run_batch(state);
  return run_single(state);
}

}  // namespace

void add_command(CLI::App& reference, Action& action, CommandSpec spec) {
  auto state = std::make_shared<CommandState>();
  state->spec = std::move(spec);
  const auto n = state->spec.params.size();
  state->raw.resize(n);
  state->flag_values.assign(n, false);
  CLI::App* sub = reference.add_subcommand(state->spec.name, state->spec.summary);
  for (std::size_t i = 0; i < n; ++i) {
    const Param& p = state->spec.params[i];
    std::string names = "--" + p.option;
    if (p.key() != p.option) names += ",--" + p.key();
    std::string help = p.help + " [" + expected_text(p) + "]";
    if (p.default_value) help += " (default " + scalar_text(*p.default_value) + ")";
    if (p.from_scene) help += " (--scene: " + p.scene_field + ")";
    CLI::Option* opt = nullptr;
    if (p.kind == Kind::flag) {
      opt = sub->add_flag_callback(
          names, [s = state.get(), i] { s->flag_values[i] = true; }, help);
    } else {
      opt = sub->add_option(names, state->raw[i], help);
      opt->type_name(p.kind == Kind::integer ? "N"
                     : p.output_file         ? "FILE"
                     : p.kind == Kind::text  ? "TEXT"
                                             : "X");
    }
    state->options.push_back(opt);
  }
  sub->add_option("--scene", state->scene_path,
                  "scene file (TOML, SI) supplying the parameters; explicit options override it")
      ->type_name("FILE");
  sub->add_option("--format", state->format, "output: json (default) or table")
      ->type_name("json|table");
  sub->add_option("--grid", state->grid,
                  "KEY=LO:HI:N or KEY=A,B,...: one output line per point of the cartesian product")
      ->type_name("KEY=LO:HI:N")
      ->expected(1)
      ->take_all();
  sub->add_flag("--batch", state->batch,
                "read JSON lines of option values on stdin, write one JSON line per input line");
  sub->footer(
      "Precedence: --grid / --batch values, then options, then --scene, then defaults. "
      "Exit status: 0 done; 2 bad input (one line on stderr, nothing on stdout; --batch and "
      "--grid: after every good line); 4 an internal error (I/O).");
  sub->callback([state, sub, &action] {
    refuse_empty_values(*sub);
    action = [state] { return run(*state); };
  });
}

}  // namespace whirlbench::cli::reference
