// JSON reader and writer: a recursive-descent parser with a depth limit (so
// hostile input cannot overflow the stack) and an exact number formatter.
#include "physics/core/json.hpp"

#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <unordered_set>

#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/utf8.hpp"

namespace telenano::json {

// ---------------------------------------------------------------- access
namespace {
const char* type_name(const Value& v) {
  if (v.is_null()) return "null";
  if (v.is_bool()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}
[[noreturn]] void wrong_type(const Value& v, const char* wanted) {
  throw InputError(std::string("expected ") + wanted + ", found " + type_name(v));
}
}  // namespace

bool Value::as_bool() const {
  if (!is_bool()) wrong_type(*this, "a boolean");
  return std::get<bool>(v_);
}
double Value::as_number() const {
  if (!is_number()) wrong_type(*this, "a number");
  return std::get<double>(v_);
}
const std::string& Value::as_string() const {
  if (!is_string()) wrong_type(*this, "a string");
  return std::get<std::string>(v_);
}
const Array& Value::as_array() const {
  if (!is_array()) wrong_type(*this, "an array");
  return std::get<Array>(v_);
}
const Object& Value::as_object() const {
  if (!is_object()) wrong_type(*this, "an object");
  return std::get<Object>(v_);
}
Array& Value::as_array() {
  if (!is_array()) wrong_type(*this, "an array");
  return std::get<Array>(v_);
}
Object& Value::as_object() {
  if (!is_object()) wrong_type(*this, "an object");
  return std::get<Object>(v_);
}

const Value* Value::find(std::string_view key) const {
  if (!is_object()) return nullptr;
  for (const auto& [k, v] : std::get<Object>(v_))
    if (k == key) return &v;
  return nullptr;
}

Value& Value::operator[](std::string_view key) {
  if (is_null()) v_ = Object{};
  auto& obj = as_object();
  for (auto& [k, v] : obj)
    if (k == key) return v;
  obj.emplace_back(std::string(key), Value());
  return obj.back().second;
}

void Value::push_back(Value v) {
  if (is_null()) v_ = Array{};
  as_array().push_back(std::move(v));
}

// ---------------------------------------------------------------- writer
std::string format_number(double x) {
  if (!std::isfinite(x)) return "null";
  if (x == std::floor(x) && std::fabs(x) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip
  return std::string(buf, res.ptr);
}

namespace {
// Strings as valid UTF-8 JSON: the usual escapes, \uXXXX for every code
// point a terminal would act on (core::is_unsafe_code_point), and bytes that
// are not UTF-8 read as Latin-1 (so a file name in another encoding still
// shows, and the output stays valid JSON).
void write_string(std::string& out, const std::string& s) {
  out += '"';
  char buf[8];
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7F) {
      if (c == '"') out += "\\\"";
      else if (c == '\\') out += "\\\\";
      else out += static_cast<char>(c);
      ++i;
      continue;
    }
    std::uint32_t cp = 0;
    std::size_t len = core::utf8_sequence(s, i, &cp);
    const bool stray = len == 0;  // not UTF-8: the byte's Latin-1 character
    if (stray) cp = c, len = 1;
    if (cp == '\n') {
      out += "\\n";
    } else if (cp == '\r') {
      out += "\\r";
    } else if (cp == '\t') {
      out += "\\t";
    } else if (core::is_unsafe_code_point(cp)) {
      std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(cp));
      out += buf;
    } else if (stray) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out.append(s, i, len);
    }
    i += len;
  }
  out += '"';
}

void write(std::string& out, const Value& v, int indent, int depth) {
  auto newline = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(d * indent), ' ');
  };
  if (v.is_null()) {
    out += "null";
  } else if (v.is_bool()) {
    out += v.as_bool() ? "true" : "false";
  } else if (v.is_number()) {
    out += format_number(v.as_number());
  } else if (v.is_string()) {
    write_string(out, v.as_string());
  } else if (v.is_array()) {
    const auto& a = v.as_array();
    out += '[';
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (i) out += indent < 0 ? ", " : ",";
      newline(depth + 1);
      write(out, a[i], indent, depth + 1);
    }
    if (!a.empty()) newline(depth);
    out += ']';
  } else {
    const auto& o = v.as_object();
    out += '{';
    for (std::size_t i = 0; i < o.size(); ++i) {
      if (i) out += indent < 0 ? ", " : ",";
      newline(depth + 1);
      write_string(out, o[i].first);
      out += ": ";
      write(out, o[i].second, indent, depth + 1);
    }
    if (!o.empty()) newline(depth);
    out += '}';
  }
}
}  // namespace

std::string Value::dump() const {
  std::string out;
  write(out, *this, -1, 0);
  return out;
}
std::string Value::dump_pretty() const {
  std::string out;
  write(out, *this, 2, 0);
  return out;
}

// ---------------------------------------------------------------- parser
namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& source, const Limits& limits)
      : s_(text), source_(source), limits_(limits) {}

  Value document() {
    skip_ws();
    Value v = value(0);
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    int line = 1, col = 1;
    for (std::size_t i = 0; i < pos_ && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw InputError(source_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + why);
  }
  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  bool eat(char c) {
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect_word(std::string_view w) {
    if (s_.substr(pos_, w.size()) != w) fail("invalid literal");
    pos_ += w.size();
  }

  Value value(int depth) {
    if (depth > limits_.max_depth) fail("nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    if (++values_ > limits_.max_values)
      fail("more than " + std::to_string(limits_.max_values) + " values (a limit of this input)");
    if (pos_ >= s_.size()) fail("unexpected end of input");
    char c = s_[pos_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return Value(string());
    if (c == 't') { expect_word("true"); return Value(true); }
    if (c == 'f') { expect_word("false"); return Value(false); }
    if (c == 'n') { expect_word("null"); return Value(nullptr); }
    if (c == '-' || (c >= '0' && c <= '9')) return Value(number());
    fail("unexpected character '" + core::printable(std::string_view(&c, 1)) + "'");
  }

  Value object(int depth) {
    ++pos_;  // '{'
    Object obj;
    // Duplicate keys: a scan while the object is small, a hash set beyond
    // (so that 100 000 keys cost 100 000 look-ups, not 5e9 comparisons).
    constexpr std::size_t kScanUpTo = 16;
    std::unordered_set<std::string> seen;
    skip_ws();
    if (eat('}')) return Value(std::move(obj));
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '"') fail("expected a string key");
      if (++keys_ > limits_.max_keys)
        fail("more than " + std::to_string(limits_.max_keys) + " keys (a limit of this input)");
      std::string key = string();
      bool duplicate = false;
      if (obj.size() < kScanUpTo) {
        for (const auto& m : obj) duplicate = duplicate || m.first == key;
      } else {
        if (seen.empty())
          for (const auto& m : obj) seen.insert(m.first);
        duplicate = !seen.insert(key).second;
      }
      if (duplicate) fail("duplicate key \"" + core::printable(key) + "\"");
      skip_ws();
      if (!eat(':')) fail("expected ':' after key");
      skip_ws();
      obj.emplace_back(std::move(key), value(depth + 1));
      skip_ws();
      if (eat('}')) break;
      if (!eat(',')) fail("expected ',' or '}' in object");
    }
    return Value(std::move(obj));
  }

  Value array(int depth) {
    ++pos_;  // '['
    Array arr;
    skip_ws();
    if (eat(']')) return Value(std::move(arr));
    for (;;) {
      skip_ws();
      arr.push_back(value(depth + 1));
      skip_ws();
      if (eat(']')) break;
      if (!eat(',')) fail("expected ',' or ']' in array");
    }
    return Value(std::move(arr));
  }

  unsigned hex4() {
    if (pos_ + 4 > s_.size()) fail("truncated \\u escape");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= unsigned(c - '0');
      else if (c >= 'a' && c <= 'f') v |= unsigned(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= unsigned(c - 'A' + 10);
      else fail("invalid \\u escape");
    }
    return v;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) fail("unterminated string");
      char c = s_[pos_++];
      if (c == '"') break;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in string");
      if (static_cast<unsigned char>(c) >= 0x80) {
        // RFC 8259 text is UTF-8: a Latin-1 or broken byte is an error here,
        // not a character that turns into something else later.
        const std::size_t len = core::utf8_sequence(s_, pos_ - 1, nullptr);
        if (len == 0) {
          --pos_;
          fail("invalid UTF-8 in a string (byte 0x" + hex_byte(static_cast<unsigned char>(c)) +
               "; save the file as UTF-8)");
        }
        out.append(s_.data() + pos_ - 1, len);
        pos_ += len - 1;
        continue;
      }
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) fail("unterminated escape");
      char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00) {
            if (!(eat('\\') && eat('u'))) fail("unpaired surrogate");
            unsigned lo = hex4();
            if (lo < 0xDC00 || lo >= 0xE000) fail("invalid low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default: fail("invalid escape '\\" + core::printable(std::string_view(&e, 1)) + "'");
      }
    }
    return out;
  }

  double number() {
    std::size_t start = pos_;
    eat('-');
    if (pos_ >= s_.size()) fail("truncated number");
    if (s_[pos_] == '0') {
      ++pos_;
    } else if (s_[pos_] >= '1' && s_[pos_] <= '9') {
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    } else {
      fail("invalid number");
    }
    if (eat('.')) {
      if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) fail("invalid fraction");
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (!eat('+')) eat('-');
      if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) fail("invalid exponent");
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    double d = 0;
    auto res = std::from_chars(s_.data() + start, s_.data() + pos_, d);
    if (res.ec == std::errc::result_out_of_range) {
      pos_ = start;
      fail("number out of range");
    }
    return d;
  }

  static std::string hex_byte(unsigned char b) {
    char buf[4];
    std::snprintf(buf, sizeof buf, "%02x", b);
    return buf;
  }

  std::string_view s_;
  const std::string& source_;
  const Limits& limits_;
  std::size_t pos_ = 0;
  std::size_t keys_ = 0, values_ = 0;
};
}  // namespace

Value parse(std::string_view text, const std::string& source, const Limits& limits) {
  return Parser(text, source, limits).document();
}

Value parse_file(const std::string& path, std::uint64_t max_bytes, const char* what, const Limits& limits) {
  return parse(core::read_input_text(path, max_bytes, what), path, limits);
}

}  // namespace telenano::json
