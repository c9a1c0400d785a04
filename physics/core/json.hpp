// A small JSON value, reader and writer (RFC 8259), used for parameter files,
// sidecars and machine-readable output. Objects keep their key order so that
// written files diff well. Parse errors give the line and column.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace telenano::json {

class Value;
using Array = std::vector<Value>;
using Member = std::pair<std::string, Value>;
using Object = std::vector<Member>;

class Value {
 public:
  Value() : v_(nullptr) {}
  Value(std::nullptr_t) : v_(nullptr) {}
  Value(bool b) : v_(b) {}
  Value(double d) : v_(d) {}
  Value(int i) : v_(static_cast<double>(i)) {}
  Value(long i) : v_(static_cast<double>(i)) {}
  Value(long long i) : v_(static_cast<double>(i)) {}
  Value(unsigned i) : v_(static_cast<double>(i)) {}
  Value(unsigned long i) : v_(static_cast<double>(i)) {}
  Value(unsigned long long i) : v_(static_cast<double>(i)) {}
  Value(const char* s) : v_(std::string(s)) {}
  Value(std::string s) : v_(std::move(s)) {}
  Value(Array a) : v_(std::move(a)) {}
  Value(Object o) : v_(std::move(o)) {}

  bool is_null() const { return std::holds_alternative<std::nullptr_t>(v_); }
  bool is_bool() const { return std::holds_alternative<bool>(v_); }
  bool is_number() const { return std::holds_alternative<double>(v_); }
  bool is_string() const { return std::holds_alternative<std::string>(v_); }
  bool is_array() const { return std::holds_alternative<Array>(v_); }
  bool is_object() const { return std::holds_alternative<Object>(v_); }

  // Typed access; throws telenano::InputError naming the expected type.
  bool as_bool() const;
  double as_number() const;
  const std::string& as_string() const;
  const Array& as_array() const;
  const Object& as_object() const;
  Array& as_array();
  Object& as_object();

  // Object look-up: nullptr when absent (or when this is not an object).
  const Value* find(std::string_view key) const;
  // Object insert-or-assign, keeping first-insertion order.
  Value& operator[](std::string_view key);
  // Array append.
  void push_back(Value v);

  // Compact single-line text; numbers with up to 17 significant digits so
  // that a double round-trips exactly. Non-finite numbers are written null.
  std::string dump() const;
  // Indented text (2 spaces) for files people read.
  std::string dump_pretty() const;

 private:
  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> v_;
};

// What one document may hold: hostile input is refused in time linear in
// its size, whatever its shape (10 000-deep nesting, 100 000 keys).
struct Limits {
  int max_depth = 200;                    // nested arrays/objects
  std::size_t max_keys = 1u << 16;        // object members, the whole document
  std::size_t max_values = 1u << 22;      // values of any kind, the whole document
};

// Parse a whole document (RFC 8259: UTF-8 text; a string that is not valid
// UTF-8 is refused). `source` names the input in error messages, which read
// "<source>:<line>:<col>: <reason>" (thrown as telenano::InputError).
Value parse(std::string_view text, const std::string& source = "<json>", const Limits& limits = {});
// Read and parse a file of at most `max_bytes` (core::read_input_file:
// telenano::FileError when it is missing, special, too large or changing).
Value parse_file(const std::string& path, std::uint64_t max_bytes = 1u << 20, const char* what = "JSON file",
                 const Limits& limits = {});

// Shortest exact text for a double (used by the CSV writers too).
std::string format_number(double x);

}  // namespace telenano::json
