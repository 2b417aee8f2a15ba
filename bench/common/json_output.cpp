#include "common/json_output.hpp"

#include <cmath>
#include <ostream>

namespace whirlbench::cli {
namespace {

std::string describe_non_finite(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "+inf" : "-inf";
}

bool is_non_finite(const Json& v) {
  return v.is_number_float() && !std::isfinite(v.get<double>());
}

}  // namespace

void set_number(Json& obj, const std::string& key, double value, std::string_view why) {
  if (std::isfinite(value)) {
    obj[key] = value;
    return;
  }
  obj[key] = nullptr;
  obj[key + "_note"] = why.empty() ? "value is " + describe_non_finite(value) : std::string(why);
}

void replace_non_finite(Json& value) {
  if (value.is_object()) {
    Json notes = Json::object();
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (is_non_finite(*it)) {
        notes[it.key() + "_note"] = "value is " + describe_non_finite(it->get<double>());
        *it = nullptr;
      } else if (it->is_array()) {
        bool any = false;
        for (auto& element : *it) {
          if (is_non_finite(element)) {
            element = nullptr;
            any = true;
          } else {
            replace_non_finite(element);
          }
        }
        if (any) notes[it.key() + "_note"] = "non-finite elements are null";
      } else {
        replace_non_finite(*it);
      }
    }
    for (auto it = notes.begin(); it != notes.end(); ++it) {
      if (!value.contains(it.key())) value[it.key()] = *it;
    }
  } else if (value.is_array()) {
    for (auto& element : value) {
      if (is_non_finite(element)) {
        element = nullptr;
      } else {
        replace_non_finite(element);
      }
    }
  }
}

std::string to_json_text(Json value, bool pretty) {
  replace_non_finite(value);
  return value.dump(pretty ? 2 : -1, ' ', false, Json::error_handler_t::replace);
}

void print_json(const Json& value, std::ostream& out, bool pretty) {
  out << to_json_text(value, pretty) << '\n';
  out.flush();
}

void print_json_line(const Json& value, std::ostream& out) {
  print_json(value, out, false);
}

}  // namespace whirlbench::cli
