// A struct's JSON members as data: one field list per struct (a key and how
// to read its value), written once and used both to write the object - in
// the list's order, which is the key order of the output - and to list its
// keys where a document or a test names them. The commands, benchmarks and
// the trainer print their results through these lists instead of writing
// `v["key"] = s.member;` once per member in each place.
//
// Names carry their unit (`radius_m`, `force_N`), and so do the JSON keys of
// the command-line contract, so a member's key is its name:
// TELENANO_JSON_MEMBERS(T, a, b, c) lists the members a, b, c of T (data, or
// getters) under their own names; json::field("key", &T::member) names a member whose key
// differs (or a member's member), json::field<T>("key", function) a value
// that is computed.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "physics/core/json.hpp"

namespace telenano::json {

// The JSON value of a member: numbers, booleans, strings and Values as
// themselves, a container (std::vector<double>, ...) as an array of its items.
template <class M>
Value to_value(const M& m) {
  if constexpr (std::is_constructible_v<Value, const M&>) {
    return Value(m);
  } else {
    Array a;
    for (const auto& item : m) a.push_back(to_value(item));
    return Value(std::move(a));
  }
}

// A number, or null where it is not finite (NaN standing for "none"):
// dump() writes a non-finite number as null anyway, this makes the Value
// itself null for whoever reads the object before it is written.
inline Value number_or_null(double x) { return std::isfinite(x) ? Value(x) : Value(nullptr); }

// One key of a T's object and how to read its value from a T.
template <class T>
struct Field {
  std::string key;
  std::function<Value(const T&)> value;
};

template <class T>
using Fields = std::vector<Field<T>>;

// A member, or anything std::invoke can call with a const T& (a function
// of T, a member function): field<T>("key", f).
template <class T, class F>
Field<T> field(std::string key, F f) {
  return {std::move(key), [f](const T& t) { return to_value(std::invoke(f, t)); }};
}
template <class T, class M>
  requires std::is_member_object_pointer_v<M T::*>
Field<T> field(std::string key, M T::*member) {
  return {std::move(key), [member](const T& t) { return to_value(t.*member); }};
}

// A member of a member: field("f_r_Hz", &Calibration::fit, &Fit::f0_Hz).
template <class T, class M, class N>
  requires std::is_member_object_pointer_v<M T::*> && std::is_member_object_pointer_v<N M::*>
Field<T> field(std::string key, M T::*outer, N M::*inner) {
  return {std::move(key), [outer, inner](const T& t) { return to_value(t.*outer.*inner); }};
}

// A number member written with number_or_null.
template <class T>
Field<T> field_or_null(std::string key, double T::*member) {
  return {std::move(key), [member](const T& t) { return number_or_null(t.*member); }};
}

// Adds t's fields to the object `out`, after the members it holds already.
template <class T>
void put(Value& out, const T& t, const Fields<T>& fields) {
  for (const Field<T>& f : fields) out[f.key] = f.value(t);
}

// t as an object of its fields.
template <class T>
Value object(const T& t, const Fields<T>& fields) {
  Value out{Object{}};
  put(out, t, fields);
  return out;
}

// Each item of `items` (a container of T) as an object of its fields.
template <class T, class Range>
Value array(const Range& items, const Fields<T>& fields) {
  Array a;
  for (const T& t : items) a.push_back(object(t, fields));
  return Value(std::move(a));
}

// The keys, in the order they are written.
template <class T>
std::vector<std::string> keys(const Fields<T>& fields) {
  std::vector<std::string> out;
  for (const Field<T>& f : fields) out.push_back(f.key);
  return out;
}

}  // namespace telenano::json

// TELENANO_JSON_MEMBERS(T, a, b, ...): the fields json::field<T>("a", &T::a),
// json::field<T>("b", &T::b), ... (a comma-separated list, to go between the
// braces of a json::Fields<T> with any other fields); a, b are data members
// or const member functions without arguments. Up to 64 of them.
#define TELENANO_JSON_MEMBERS(T, ...) \
  __VA_OPT__(TELENANO_JSON_EXPAND_(TELENANO_JSON_MEMBER_(T, __VA_ARGS__)))
#define TELENANO_JSON_MEMBER_(T, m, ...) \
  ::telenano::json::field<T>(#m, &T::m) __VA_OPT__(, TELENANO_JSON_AGAIN_ TELENANO_JSON_PARENS_(T, __VA_ARGS__))
#define TELENANO_JSON_AGAIN_() TELENANO_JSON_MEMBER_
#define TELENANO_JSON_PARENS_ ()
#define TELENANO_JSON_EXPAND_(...) TELENANO_JSON_EXPAND3_(TELENANO_JSON_EXPAND3_(TELENANO_JSON_EXPAND3_(TELENANO_JSON_EXPAND3_(__VA_ARGS__))))
#define TELENANO_JSON_EXPAND3_(...) TELENANO_JSON_EXPAND2_(TELENANO_JSON_EXPAND2_(TELENANO_JSON_EXPAND2_(TELENANO_JSON_EXPAND2_(__VA_ARGS__))))
#define TELENANO_JSON_EXPAND2_(...) TELENANO_JSON_EXPAND1_(TELENANO_JSON_EXPAND1_(TELENANO_JSON_EXPAND1_(TELENANO_JSON_EXPAND1_(__VA_ARGS__))))
#define TELENANO_JSON_EXPAND1_(...) __VA_ARGS__
