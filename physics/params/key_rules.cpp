#include "physics/params/key_rules.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::physics {

namespace {
std::string num(double x) { return json::format_number(x); }
}  // namespace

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
    case KeyType::integer: return "[" + num(rule.min) + ", " + num(rule.max) + "] (a whole number)";
    case KeyType::number: break;
  }
  return "[" + num(rule.min) + ", " + num(rule.max) + "] " + rule.unit;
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

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string did_you_mean(std::string_view key, const std::vector<std::string_view>& candidates) {
  std::string_view best;
  std::size_t best_d = 1000;
  for (std::string_view c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best_d <= 4 ? "; did you mean '" + std::string(best) + "'?" : "";
}

}  // namespace telenano::physics
