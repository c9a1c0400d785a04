#include "physics/params/key_rules.hpp"

#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::physics {

std::string shown_value(const json::Value& v) {
  if (v.is_string()) return "'" + v.as_string() + "'";
  return v.dump();
}

std::string choices_text(const KeyRule& rule) {
  std::string out;
  if (rule.choices)
    for (const char* c : *rule.choices) out += (out.empty() ? "" : "|") + std::string(c);
  return out;
}

std::string allowed_text(const KeyRule& rule) {
  switch (rule.type) {
    case KeyType::choice: return "one of " + choices_text(rule);
    case KeyType::text: return "a string";
    case KeyType::integer: return bounds_text(rule.min, rule.max) + " (a whole number)";
    case KeyType::number: break;
  }
  return range_text(rule.min, rule.max, rule.unit);
}

double checked_value(const KeyRule& rule, const json::Value& value, const std::string& origin) {
  const std::string head = origin + ": key '" + std::string(rule.key) + "' = " + shown_value(value);
  if (rule.type == KeyType::choice) {
    if (value.is_string() && rule.choices)
      for (std::size_t i = 0; i < rule.choices->size(); ++i)
        if (value.as_string() == (*rule.choices)[i]) return double(i);
    throw InputError(head + " is not allowed (allowed: " + allowed_text(rule) + ")");
  }
  if (rule.type == KeyType::text) throw InputError(head + ": a text key has no number (allowed: a string)");
  if (!value.is_number()) throw InputError(head + " is not a number (allowed range " + allowed_text(rule) + ")");
  const double v = value.as_number();
  if (!std::isfinite(v) || v < rule.min || v > rule.max || (rule.type == KeyType::integer && v != std::floor(v)))
    throw InputError(head + " is out of range (allowed range " + allowed_text(rule) + ")");
  return v;
}

std::string checked_text(const KeyRule& rule, const json::Value& value, const std::string& origin) {
  if (!value.is_string())
    throw InputError(origin + ": key '" + std::string(rule.key) + "' = " + shown_value(value) +
                     " is not a string (allowed: a string)");
  return value.as_string();
}

std::vector<std::string> string_list(const json::Value* v, const std::string& origin, const char* field) {
  std::vector<std::string> out;
  if (!v) return out;
  if (!v->is_array()) throw InputError(origin + ": '" + field + "' must be an array of strings");
  for (const auto& item : v->as_array()) {
    if (!item.is_string()) throw InputError(origin + ": '" + field + "' must be an array of strings");
    out.push_back(item.as_string());
  }
  return out;
}

}  // namespace telenano::physics
