#include "haptics/devices/param_fields.hpp"

#include <algorithm>
#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::haptics {

namespace {
// "[MIN, MAX] UNIT (DOC)", the unit and the doc when the field has them.
std::string allowed(const physics::NumberField& f) {
  return physics::bounds_text(f.min, f.max) + (*f.unit ? std::string(" ") + f.unit : "") +
         (*f.doc ? std::string(" (") + f.doc + ")" : "");
}
}  // namespace

void throw_out_of_range(const std::string& source, const physics::NumberField& f, double value) {
  throw InputError(source + ": '" + f.key + "' = " + json::format_number(value) + " is outside " + allowed(f));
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
  if (!v->is_number()) throw InputError(source_ + ": '" + f.key + "' must be a number in " + allowed(f));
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
    throw InputError(source_ + ": '" + key + "' must be an integer in " + physics::bounds_text(min, max));
  value = static_cast<int>(x);
  return *this;
}

FieldReader& FieldReader::boolean(const char* key, bool& value) {
  const json::Value* v = take(key);
  if (!v) return *this;
  if (!v->is_bool()) throw InputError(source_ + ": '" + key + "' must be true or false");
  value = v->as_bool();
  return *this;
}

FieldReader& FieldReader::text(const char* key, std::string& value) {
  const json::Value* v = take(key);
  if (!v) return *this;
  if (!v->is_string()) throw InputError(source_ + ": '" + key + "' must be a string");
  value = v->as_string();
  return *this;
}

const json::Value* FieldReader::object(const char* key) {
  const json::Value* v = take(key);
  if (v && !v->is_object()) throw InputError(source_ + ": '" + key + "' must be an object");
  return v;
}

const json::Value* FieldReader::array(const char* key) {
  const json::Value* v = take(key);
  if (v && !v->is_array()) throw InputError(source_ + ": '" + key + "' must be an array");
  return v;
}

FieldReader& FieldReader::numbers(const char* key, std::vector<double>& values, double min, double max,
                                  std::size_t min_count, std::size_t max_count) {
  const json::Value* v = array(key);
  if (!v) return *this;
  const json::Array& items = v->as_array();
  if (items.size() < min_count || items.size() > max_count)
    throw InputError(source_ + ": '" + key + "' must hold " + std::to_string(min_count) + " to " +
                     std::to_string(max_count) + " numbers, not " + std::to_string(items.size()));
  std::vector<double> read;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double x = items[i].is_number() ? items[i].as_number() : NAN;
    if (!std::isfinite(x) || x < min || x > max)
      throw InputError(source_ + ": '" + key + "'[" + std::to_string(i) + "] must be a number in [" +
                       json::format_number(min) + ", " + json::format_number(max) + "]");
    read.push_back(x);
  }
  values = std::move(read);
  return *this;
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
