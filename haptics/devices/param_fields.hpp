// Strict reading of the haptics devices' own parameter files (a flat JSON
// object a device) on the machinery of the physics parameter schema
// (physics/params/field_schema.hpp): each numeric field is a row with its
// key, unit, bounds and doc; unknown keys (answered with the nearest known
// one), wrong types and out-of-range values are telenano::InputError naming
// the source, the key, the value and the allowed range. The same rows check
// a struct built in code (validate) and write it back (to_json).
#pragma once

#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "physics/params/field_schema.hpp"

namespace telenano::haptics {

// A numeric field of struct T: its row, and where T keeps it.
template <class T>
struct FieldRow {
  physics::NumberField field;
  double T::*member;
};

// InputError "SOURCE: key 'K' = V is out of range (allowed range [MIN, MAX] UNIT: DOC)".
[[noreturn]] void throw_out_of_range(const std::string& source, const physics::NumberField& field, double value);

// Every row of `object` within its range; InputError (throw_out_of_range) otherwise.
template <class T>
void check_fields(const std::vector<FieldRow<T>>& rows, const T& object, const std::string& source);
template <class T>
void fields_to_json(const std::vector<FieldRow<T>>& rows, const T& object, json::Value& out);
template <class T>
std::vector<physics::NumberField> fields_of(const std::vector<FieldRow<T>>& rows);

class FieldReader {
 public:
  // `object` must be a JSON object; `source` names it in messages.
  FieldReader(const json::Value& object, std::string source);

  // Read the field into `value` when present (within its range).
  FieldReader& number(const physics::NumberField& field, double& value);
  // The same for a key with bounds only (no unit or doc to say).
  FieldReader& number(const char* key, double& value, double min, double max) {
    return number(physics::NumberField{key, "", min, max, ""}, value);
  }
  // Every row of `rows` into `object`.
  template <class T>
  FieldReader& numbers(const std::vector<FieldRow<T>>& rows, T& object) {
    for (const FieldRow<T>& r : rows) number(r.field, object.*(r.member));
    return *this;
  }
  FieldReader& integer(const char* key, int& value, int min, int max);
  FieldReader& boolean(const char* key, bool& value);
  FieldReader& text(const char* key, std::string& value);
  // A nested object (read by the caller); nullptr when absent.
  const json::Value* object(const char* key);
  // An array (its items read by the caller); nullptr when absent.
  const json::Value* array(const char* key);
  // An array of numbers, each within [min, max], between min_count and
  // max_count of them; `values` unchanged when absent.
  FieldReader& numbers(const char* key, std::vector<double>& values, double min, double max, std::size_t min_count,
                       std::size_t max_count);
  // Throws when the object has a key no call above named (with the nearest known one).
  void finish() const;

  const std::string& source() const { return source_; }

 private:
  const json::Value* take(const char* key);
  const json::Value& object_;
  std::string source_;
  std::vector<std::string> known_;
};

// ---- templates ------------------------------------------------------------

template <class T>
void check_fields(const std::vector<FieldRow<T>>& rows, const T& object, const std::string& source) {
  for (const FieldRow<T>& r : rows) {
    const double v = object.*(r.member);
    if (!(v >= r.field.min && v <= r.field.max)) throw_out_of_range(source, r.field, v);
  }
}

template <class T>
void fields_to_json(const std::vector<FieldRow<T>>& rows, const T& object, json::Value& out) {
  for (const FieldRow<T>& r : rows) out[r.field.key] = object.*(r.member);
}

template <class T>
std::vector<physics::NumberField> fields_of(const std::vector<FieldRow<T>>& rows) {
  std::vector<physics::NumberField> fields;
  for (const FieldRow<T>& r : rows) fields.push_back(r.field);
  return fields;
}

}  // namespace telenano::haptics
