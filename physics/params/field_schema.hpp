// The machinery of a parameter table, shared by the physics parameter set
// (physics/params/params_schema.cpp) and the haptics devices' files
// (haptics/devices/param_fields.hpp): a numeric key with its unit, bounds
// and doc; the range as every message and docs table writes it; the known
// key nearest to an unknown one ("did you mean").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace telenano::physics {

struct NumberField {
  const char* key;   // as in the files: "T_m_s"
  const char* unit;  // SI: "s", "V/m", "1" for a pure number
  double min, max;   // inclusive
  const char* doc;   // one sentence (and the thesis' symbol or table)
};

// "[1e-06, 10]": the bounds; range_text adds the unit, "[1e-06, 10] s".
std::string bounds_text(double min, double max);
std::string range_text(double min, double max, const char* unit);
std::string range_text(const NumberField& field);

// Levenshtein distance between two keys.
std::size_t edit_distance(std::string_view a, std::string_view b);
// "; did you mean 'T_m_s'?" for the first of `known` nearest to `key`, when
// it is within 4 edits; "" otherwise.
std::string did_you_mean(std::string_view key, const std::vector<std::string_view>& known);

// "| key | unit | range | meaning |" rows, for the docs.
std::string fields_markdown(const std::vector<NumberField>& fields);

}  // namespace telenano::physics
