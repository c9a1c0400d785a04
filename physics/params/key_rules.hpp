// The checks every keyed data file shares (DESIGN.md "Parameters"): one
// value against its key's rule (unit and inclusive bounds, a whole number,
// one of a list of choices, or free text) with a one-line error naming the
// origin, the key, the value and what is allowed; and "did you mean" for a
// key that is not in the schema. The parameter sets (params.cpp) and the
// rig files (haptics/slaves/rig_file.cpp) are both checked through these.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "physics/core/json.hpp"
#include "physics/params/field_schema.hpp"

namespace telenano::physics {

enum class KeyType { number, integer, choice, text };

// One key's rule. `choices` is read only for KeyType::choice.
struct KeyRule {
  std::string_view key;
  KeyType type = KeyType::number;
  const char* unit = "";   // "m", "1" for dimensionless, "" for choices and text
  double min = 0, max = 0;  // inclusive (number, integer)
  const std::vector<const char*>* choices = nullptr;
};

// "'text'" for a string, the JSON text otherwise.
std::string shown_value(const json::Value& value);
// "a|b|c" of a choice rule.
std::string choices_text(const KeyRule& rule);
// "one of a|b", "[min, max] unit", "[min, max] (a whole number)", "a string".
std::string allowed_text(const KeyRule& rule);

// The stored number of a number, integer or choice key (a choice gives its
// index). telenano::InputError otherwise:
//   "<origin>: key 'k' = v is out of range (allowed range [a, b] unit)".
double checked_value(const KeyRule& rule, const json::Value& value, const std::string& origin);
// The text of a text key (InputError when the value is not a string).
std::string checked_text(const KeyRule& rule, const json::Value& value, const std::string& origin);

// The range texts and "did you mean" are physics/params/field_schema.hpp's.

// The strings of an optional array field ("notes", "errata"); empty when v
// is null; telenano::InputError naming ORIGIN and FIELD when it is not an
// array of strings.
std::vector<std::string> string_list(const json::Value* v, const std::string& origin, const char* field);

}  // namespace telenano::physics
