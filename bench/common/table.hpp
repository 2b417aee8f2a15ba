// `--format table`: the commands' JSON rendered for people.
#pragma once

#include <string>
#include <vector>

#include "common/json_output.hpp"

namespace whirlbench::cli {

// One result object as aligned "name  value" lines; nested objects print as "outer.inner", arrays
// of objects as a small table with one row per element, arrays of scalars comma-separated.
std::string render_table(const Json& object);

// Many result objects (the batch forms) as one table: a column for every scalar field, nested
// objects' scalars as "outer.inner" columns, in first-seen order; arrays are left out.
std::string render_rows(const std::vector<Json>& rows);

// A scalar as text: numbers with 10 significant digits, null as "-", strings bare.
std::string scalar_text(const Json& value);

}  // namespace whirlbench::cli
