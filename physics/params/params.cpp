// The parameter loader: file -> raw values -> overrides -> defaults ->
// bounds -> typed Params. Every rejection is one line naming the origin
// (file or command line), the key, the value and what is allowed.
#include "physics/params/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "physics/core/error.hpp"
#include "physics/params/key_rules.hpp"

namespace telenano::physics {

namespace {

std::string num(double x) { return json::format_number(x); }

KeyRule rule_of(const ParamSpec& s) {
  return KeyRule{s.key, s.choices.empty() ? KeyType::number : KeyType::choice, s.unit, s.min, s.max, &s.choices};
}

std::string shown(const json::Value& v) { return shown_value(v); }
std::string choices_text(const ParamSpec& s) { return physics::choices_text(rule_of(s)); }
std::string allowed_text(const ParamSpec& s) { return physics::allowed_text(rule_of(s)); }

[[noreturn]] void unknown_key(const RawParam& raw) {
  std::vector<std::string_view> keys;
  for (const auto& s : param_schema()) keys.emplace_back(s.key);
  throw InputError(raw.origin + ": unknown key '" + raw.key + "' = " + shown(raw.value) +
                   " (not a parameter; docs/physics.md lists the keys" + did_you_mean(raw.key, keys) + ")");
}

// Convert a raw value to the stored double (a choice becomes its index).
double checked_value(const ParamSpec& s, const RawParam& raw) { return physics::checked_value(rule_of(s), raw.value, raw.origin); }

// Checks that involve two keys.
void cross_checks(const Params& p, const std::string& origin) {
  const auto& e = p.environment;
  if (e.meniscus_break_distance_m < e.meniscus_formation_distance_m)
    throw InputError(origin + ": key 'meniscus_break_distance_m' = " + num(e.meniscus_break_distance_m) +
                     " is out of range (allowed range [meniscus_formation_distance_m = " +
                     num(e.meniscus_formation_distance_m) + ", 1e-05] m: the meniscus cannot break before it forms)");
  const auto& i = p.interaction;
  if (i.cutoff_width_m > i.cutoff_m)
    throw InputError(origin + ": key 'surface_force_cutoff_width_m' = " + num(i.cutoff_width_m) +
                     " is out of range (allowed range [0, surface_force_cutoff_m = " + num(i.cutoff_m) + "] m)");
}

// Resolve raw values (file first, then overrides) into a validated set.
Params resolve(std::vector<RawParam> raws, const ParamOverrides& overrides, const std::string& origin) {
  std::map<std::string, RawParam> given;
  for (auto& r : raws) {
    if (!find_param(r.key)) unknown_key(r);
    given[r.key] = std::move(r);
  }
  for (const auto& r : overrides) {
    if (!find_param(r.key)) unknown_key(r);
    given[r.key] = r;
  }
  Params p;
  p.origin = origin;
  for (const auto& s : param_schema()) {
    auto it = given.find(s.key);
    double v = 0;
    if (it != given.end()) {
      v = checked_value(s, it->second);
    } else if (s.need == ParamNeed::required) {
      throw InputError(origin + ": missing required key '" + s.key + "' (value: none; allowed range " +
                       allowed_text(s) + "; " + s.doc + ")");
    } else if (s.need == ParamNeed::defaulted) {
      v = s.default_value;
    } else {
      v = s.derive(p);
      if (!std::isfinite(v) || v < s.min || v > s.max)
        throw InputError(origin + ": key '" + s.key + "' = " + num(v) + " (derived: " + s.derived_doc +
                         ") is out of range (allowed range " + allowed_text(s) + ")");
    }
    s.set(p, v);
  }
  cross_checks(p, origin);
  return p;
}

}  // namespace

double validate_param(const RawParam& raw) {
  const ParamSpec* s = find_param(raw.key);
  if (!s) unknown_key(raw);
  return checked_value(*s, raw);
}

RawParam raw_param_from_text(const std::string& key, const std::string& text, const std::string& origin) {
  RawParam r{key, json::Value(text), origin};
  const ParamSpec* s = find_param(key);
  if (s && s->choices.empty()) {
    // Numbers are parsed strictly; anything else stays text and is then
    // reported as "not a number" with the key's range.
    char* end = nullptr;
    const double d = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size()) r.value = json::Value(d);
  }
  return r;
}

ParamOverrides parse_overrides(const std::string& text, const std::string& origin) {
  ParamOverrides out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(origin + ": '" + item + "' is not key=value (e.g. tip_radius_m=20e-9)");
    RawParam r = raw_param_from_text(item.substr(0, eq), item.substr(eq + 1), origin);
    out.push_back(std::move(r));
  }
  return out;
}

Params params_from_json(const json::Value& doc, const std::string& origin, const ParamOverrides& overrides) {
  if (!doc.is_object()) throw InputError(origin + ": a parameter file is a JSON object {\"source\", \"values\", ...}");
  static const char* top_keys[] = {"preset", "source", "errata", "notes", "values"};
  for (const auto& [k, v] : doc.as_object())
    if (std::find_if(std::begin(top_keys), std::end(top_keys), [&](const char* t) { return k == t; }) ==
        std::end(top_keys))
      throw InputError(origin + ": unknown top-level key '" + k + "' = " + shown(v) +
                       " (allowed: preset, source, errata, notes, values)");
  const json::Value* source = doc.find("source");
  if (!source || !source->is_string() || source->as_string().empty())
    throw InputError(origin + ": missing required key 'source' (a string naming where the values come from)");
  const json::Value* values = doc.find("values");
  if (!values || !values->is_object())
    throw InputError(origin + ": missing required key 'values' (an object of key: value)");
  std::vector<RawParam> raws;
  for (const auto& [k, v] : values->as_object()) raws.push_back({k, v, origin});
  Params p = resolve(std::move(raws), overrides, origin);
  if (const json::Value* name = doc.find("preset")) {
    if (!name->is_string()) throw InputError(origin + ": 'preset' must be a string");
    p.preset = name->as_string();
  }
  p.source = source->as_string();
  p.errata = string_list(doc.find("errata"), origin, "errata");
  p.notes = string_list(doc.find("notes"), origin, "notes");
  return p;
}

Params load_params(const std::string& path, const ParamOverrides& overrides) {
  // A parameter set is a few kB; 1 MiB is far more than any can need.
  return params_from_json(json::parse_file(path, 1u << 20, "parameter file"), path, overrides);
}

Params params_from_overrides(const ParamOverrides& overrides) {
  Params p = resolve({}, overrides, "command line");
  p.source = "command line";
  return p;
}

double param_value(const Params& params, std::string_view key) {
  const ParamSpec* s = find_param(key);
  if (!s) throw InputError("unknown parameter key '" + std::string(key) + "'");
  return s->get(params);
}

json::Value params_to_json(const Params& p) {
  json::Value doc;
  if (!p.preset.empty()) doc["preset"] = p.preset;
  doc["source"] = p.source;
  json::Array errata, notes;
  for (const auto& e : p.errata) errata.emplace_back(e);
  for (const auto& n : p.notes) notes.emplace_back(n);
  doc["errata"] = errata;
  doc["notes"] = notes;
  json::Value values = json::Object{};
  for (const auto& s : param_schema()) {
    const double v = s.get(p);
    if (s.choices.empty())
      values[s.key] = v;
    else
      values[s.key] = s.choices[static_cast<std::size_t>(v)];
  }
  doc["values"] = values;
  return doc;
}

std::string param_schema_markdown() {
  std::ostringstream out;
  out << "| key | group | unit | allowed | default | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& s : param_schema()) {
    std::string def;
    if (s.need == ParamNeed::required)
      def = "**required**";
    else if (s.need == ParamNeed::derived)
      def = std::string("derived: ") + s.derived_doc;
    else if (!s.choices.empty())
      def = s.choices[static_cast<std::size_t>(s.default_value)];
    else
      def = num(s.default_value);
    std::string allowed = s.choices.empty() ? bounds_text(s.min, s.max) : choices_text(s);
    out << "| `" << s.key << "` | " << s.group << " | " << (s.unit[0] ? s.unit : "-") << " | " << allowed << " | "
        << def << " | " << s.doc << " |\n";
  }
  return out.str();
}

}  // namespace telenano::physics
