#include "harness/json_schema.hpp"

#include <regex>
#include <set>
#include <stdexcept>

namespace whirlbench::harness {
namespace {

bool has_type(const json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "number") return v.is_number();
  if (t == "integer") return v.is_number_integer() || v.is_number_unsigned();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  throw std::invalid_argument("schema: unknown type " + t);
}

void check(const json& v, const json& s, const std::string& at, std::vector<std::string>& out) {
  static const std::set<std::string> known = {
      "$schema",   "$id",      "title",    "description",      "type",
      "const",     "enum",     "required", "properties",       "additionalProperties",
      "items",     "minItems", "minimum",  "exclusiveMinimum", "exclusiveMaximum",
      "minLength", "pattern"};
  for (const auto& [k, _] : s.items()) {
    if (!known.count(k))
      throw std::invalid_argument("schema: unsupported keyword " + k + " at " + at);
  }
  const std::string where = at.empty() ? "/" : at;
  if (s.contains("type")) {
    bool ok = false;
    if (s["type"].is_array()) {
      for (const auto& t : s["type"]) ok = ok || has_type(v, t.get<std::string>());
    } else {
      ok = has_type(v, s["type"].get<std::string>());
    }
    if (!ok) {
      out.push_back(where + ": type " + std::string(v.type_name()) + ", expected " +
                    s["type"].dump());
      return;
    }
  }
  if (s.contains("const") && v != s["const"])
    out.push_back(where + ": " + v.dump() + " != " + s["const"].dump());
  if (s.contains("enum")) {
    bool ok = false;
    for (const auto& e : s["enum"]) ok = ok || v == e;
    if (!ok) out.push_back(where + ": " + v.dump() + " not in " + s["enum"].dump());
  }
  if (v.is_number()) {
    const double x = v.get<double>();
    if (s.contains("minimum") && x < s["minimum"].get<double>())
      out.push_back(where + ": below minimum");
    if (s.contains("exclusiveMinimum") && !(x > s["exclusiveMinimum"].get<double>()))
      out.push_back(where + ": not above exclusiveMinimum");
    if (s.contains("exclusiveMaximum") && !(x < s["exclusiveMaximum"].get<double>()))
      out.push_back(where + ": not below exclusiveMaximum");
  }
  if (v.is_string()) {
    const auto str = v.get<std::string>();
    if (s.contains("minLength") && str.size() < s["minLength"].get<std::size_t>())
      out.push_back(where + ": shorter than minLength");
    if (s.contains("pattern") &&
        !std::regex_search(str, std::regex(s["pattern"].get<std::string>()))) {
      out.push_back(where + ": \"" + str.substr(0, 80) + "\" does not match " +
                    s["pattern"].get<std::string>());
    }
  }
  if (v.is_object()) {
    if (s.contains("required")) {
      for (const auto& r : s["required"]) {
        if (!v.contains(r.get<std::string>()))
          out.push_back(where + ": missing required \"" + r.get<std::string>() + "\"");
      }
    }
    const json props = s.value("properties", json::object());
    for (const auto& [k, child] : v.items()) {
      if (props.contains(k)) {
        check(child, props[k], at + "/" + k, out);
      } else if (s.contains("additionalProperties")) {
        const auto& ap = s["additionalProperties"];
        if (ap.is_boolean()) {
          if (!ap.get<bool>()) out.push_back(where + ": unexpected property \"" + k + "\"");
        } else {
          check(child, ap, at + "/" + k, out);
        }
      }
    }
  }
  if (v.is_array()) {
    if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>())
      out.push_back(where + ": fewer than minItems");
    if (s.contains("items")) {
      for (std::size_t i = 0; i < v.size(); ++i)
        check(v[i], s["items"], at + "/" + std::to_string(i), out);
    }
  }
}

}  // namespace

std::vector<std::string> validate_against_schema(const json& document, const json& schema) {
  std::vector<std::string> out;
  check(document, schema, "", out);
  return out;
}

}  // namespace whirlbench::harness
