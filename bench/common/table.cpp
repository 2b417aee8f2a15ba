#include "common/table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace whirlbench::cli {
namespace {

bool is_scalar(const Json& v) {
  return !v.is_object() && !v.is_array();
}

void flatten(const Json& object, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, name, out);
    } else if (is_scalar(*it)) {
      out.emplace_back(name, scalar_text(*it));
    }
  }
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string grid(const std::vector<std::string>& columns,
                 const std::vector<std::map<std::string, std::string>>& rows,
                 const std::string& indent) {
  std::vector<std::size_t> width(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    width[c] = columns[c].size();
    for (const auto& row : rows) {
      auto it = row.find(columns[c]);
      if (it != row.end()) width[c] = std::max(width[c], it->second.size());
    }
  }
  std::string out = indent;
  for (std::size_t c = 0; c < columns.size(); ++c) out += pad(columns[c], width[c] + 2);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  out += '\n';
  for (const auto& row : rows) {
    std::string line = indent;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      auto it = row.find(columns[c]);
      line += pad(it == row.end() ? "" : it->second, width[c] + 2);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + '\n';
  }
  return out;
}

std::vector<std::map<std::string, std::string>> rows_of(const std::vector<Json>& objects,
                                                        std::vector<std::string>& columns) {
  std::vector<std::map<std::string, std::string>> rows;
  for (const auto& object : objects) {
    std::vector<std::pair<std::string, std::string>> cells;
    if (object.is_object()) {
      flatten(object, "", cells);
    } else {
      cells.emplace_back("value", scalar_text(object));
    }
    std::map<std::string, std::string> row;
    for (auto& [name, text] : cells) {
      if (std::find(columns.begin(), columns.end(), name) == columns.end()) columns.push_back(name);
      row[name] = std::move(text);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

std::string scalar_text(const Json& value) {
  if (value.is_null()) return "-";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  if (value.is_number_unsigned()) return std::to_string(value.get<unsigned long long>());
  if (value.is_number_float()) {
    const double x = value.get<double>();
    if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "+inf" : "-inf");
    return fmt::format("{:.10g}", x);
  }
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::string render_table(const Json& object) {
  if (!object.is_object()) return scalar_text(object) + "\n";
  std::vector<std::pair<std::string, std::string>> lines;
  std::vector<std::pair<std::string, std::string>> blocks;  // arrays of objects, rendered after
  std::function<void(const Json&, const std::string&)> walk = [&](const Json& o,
                                                                  const std::string& prefix) {
    for (auto it = o.begin(); it != o.end(); ++it) {
      const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
      if (it->is_object()) {
        walk(*it, name);
      } else if (it->is_array()) {
        const bool objects = !it->empty() && std::all_of(it->begin(), it->end(), [](const Json& e) {
          return e.is_object();
        });
        if (objects) {
          std::vector<Json> elements(it->begin(), it->end());
          std::vector<std::string> columns;
          auto rows = rows_of(elements, columns);
          blocks.emplace_back(name, grid(columns, rows, "  "));
        } else {
          std::string text;
          for (const auto& e : *it) {
            if (!text.empty()) text += ", ";
            text += is_scalar(e) ? scalar_text(e) : e.dump();
          }
          lines.emplace_back(name, it->empty() ? "(none)" : text);
        }
      } else {
        lines.emplace_back(name, scalar_text(*it));
      }
    }
  };
  walk(object, "");
  std::size_t width = 0;
  for (const auto& [name, text] : lines) width = std::max(width, name.size());
  std::string out;
  for (const auto& [name, text] : lines) out += pad(name, width + 2) + text + '\n';
  for (const auto& [name, text] : blocks) out += "\n" + name + ":\n" + text;
  return out;
}

std::string render_rows(const std::vector<Json>& objects) {
  std::vector<std::string> columns;
  auto rows = rows_of(objects, columns);
  return grid(columns, rows, "");
}

}  // namespace whirlbench::cli
