// JSON output of the command line. Every command prints one JSON object (or JSON lines in batch
// form). Numbers are never printed as "inf" or "nan": a non-finite value becomes null, with an
// explanatory "<key>_note" field beside it.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace whirlbench::cli {

// Objects keep their fields in the order they were written (people read this output too).
using Json = nlohmann::ordered_json;

// obj[key] = value when finite; otherwise obj[key] = null and obj[key + "_note"] = why (or, when
// why is empty, a note naming the value: "+inf", "-inf" or "nan").
void set_number(Json& obj, const std::string& key, double value, std::string_view why = {});

// Replaces every non-finite number in the tree by null, adding a "<key>_note" field to the object
// holding it (array elements get a note on the array's owner). A safety net: set_number is the
// way to say why.
void replace_non_finite(Json& value);

// The JSON text: pretty (indent 2) or compact (one line), non-finite numbers replaced, invalid
// UTF-8 replaced, no trailing newline.
std::string to_json_text(Json value, bool pretty);

// Prints the object followed by a newline and flushes.
void print_json(const Json& value, std::ostream& out, bool pretty = true);
// One JSON line (compact) followed by a newline, flushed: the batch forms' output.
void print_json_line(const Json& value, std::ostream& out);

}  // namespace whirlbench::cli
