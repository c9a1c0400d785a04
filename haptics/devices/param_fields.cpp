#include "haptics/devices/param_fields.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::haptics {

void throw_out_of_range(const std::string& source, const physics::NumberField& f, double value) {
  throw InputError(source + ": key '" + f.key + "' = " + json::format_number(value) + " is out of range (allowed range " +
                   physics::range_text(f) + ": " + f.doc + ")");
}

FieldReader::FieldReader(const json::Value& object, std::string source) : object_(object), source_(std::move(source)) {
  if (!object_.is_object()) throw InputError(source_ + ": expected a JSON object");
}

const json::Value* FieldReader::take(const char* key) {
  known_.emplace_back(key);
  return object_.find(key);
}

FieldReader& FieldReader::number(const physics::NumberField& f, double& value) {
  const json::Value* v = take(f.key);
  if (!v) return *this;
  if (!v->is_number())
    throw InputError(source_ + ": key '" + f.key + "' = " + v->dump() + " is not a number (allowed range " +
                     physics::range_text(f) + ": " + f.doc + ")");
  const double x = v->as_number();
  if (!std::isfinite(x) || x < f.min || x > f.max) throw_out_of_range(source_, f, x);
  value = x;
  return *this;
}

FieldReader& FieldReader::integer(const char* key, int& value, int min, int max) {
  const json::Value* v = take(key);
  if (!v) return *this;
  const double x = v->is_number() ? v->as_number() : NAN;
  if (!(x >= min && x <= max) || x != std::floor(x))
    throw InputError(source_ + ": key '" + key + "' = " + v->dump() + " is not an integer in " +
                     physics::bounds_text(min, max));
  value = static_cast<int>(x);
  return *this;
}

FieldReader& FieldReader::boolean(const char* key, bool& value) {
  const json::Value* v = take(key);
  if (!v) return *this;
  if (!v->is_bool()) throw InputError(source_ + ": key '" + key + "' must be true or false");
  value = v->as_bool();
  return *this;
}

FieldReader& FieldReader::text(const char* key, std::string& value) {
  const json::Value* v = take(key);
  if (!v) return *this;
  if (!v->is_string()) throw InputError(source_ + ": key '" + key + "' must be a string");
  value = v->as_string();
  return *this;
}

const json::Value* FieldReader::object(const char* key) {
  const json::Value* v = take(key);
  if (v && !v->is_object()) throw InputError(source_ + ": key '" + key + "' must be an object");
  return v;
}

void FieldReader::finish() const {
  for (const auto& [key, value] : object_.as_object()) {
    (void)value;
    if (key.rfind("_", 0) == 0 || key == "doc") continue;  // comments: "_note", "doc"
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      std::string list;
      std::vector<std::string_view> names;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k, names.emplace_back(k);
      throw InputError(source_ + ": unknown key '" + key + "' (known: " + list + physics::did_you_mean(key, names) + ")");
    }
  }
}

}  // namespace telenano::haptics
