// Strict reading of a flat JSON parameter object into a struct: each field
// is declared with its bounds; unknown keys, wrong types and out-of-range
// values are telenano::InputError naming the source, the key, the value and
// the allowed range. (Used for the haptics' own parameter files.)
#pragma once

#include <string>
#include <vector>

#include "physics/core/json.hpp"

namespace telenano::haptics {

class FieldReader {
 public:
  // `object` must be a JSON object; `source` names it in messages.
  FieldReader(const json::Value& object, std::string source);

  // Read `key` into `value` when present, checking min <= value <= max.
  FieldReader& number(const char* key, double& value, double min, double max);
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
  // Throws when the object has a key no call above named.
  void finish() const;

  const std::string& source() const { return source_; }

 private:
  const json::Value* take(const char* key);
  const json::Value& object_;
  std::string source_;
  std::vector<std::string> known_;
};

}  // namespace telenano::haptics
