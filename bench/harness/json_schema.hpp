// A checker for the subset of JSON Schema (draft 2020-12) that results.schema.json uses: type
// (one or a list), const, enum, required, properties, additionalProperties (false or a schema),
// items, minItems, minimum, exclusiveMinimum, exclusiveMaximum, minLength, pattern. Other keywords
// ($schema, $id, title, description) are annotations and ignored; an unknown keyword is an error
// in the schema, so the checker never silently skips a constraint it does not implement.
#pragma once

#include <string>
#include <vector>

#include "harness/json_util.hpp"

namespace whirlbench::harness {

// Every violation, as "<json pointer>: <what>"; empty when the document conforms.
std::vector<std::string> validate_against_schema(const json& document, const json& schema);

}  // namespace whirlbench::harness
