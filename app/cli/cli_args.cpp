#include "app/cli/cli_args.hpp"

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "physics/core/error.hpp"

namespace telenano::app {

std::optional<double> parse_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* first = text.data();
  if (*first == '+') ++first;
  double v = 0;
  auto res = std::from_chars(first, text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(const std::string& text) {
  if (text.empty()) return std::nullopt;
  long long v = 0;
  auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

namespace {
std::string fmt(double x) {
  std::ostringstream ss;
  ss << x;
  return ss.str();
}
}  // namespace

std::string number_problem(const std::string& text, double min, double max) {
  const auto v = parse_double(text);
  if (!v) return "'" + text + "' is not a finite number";
  if (*v < min || *v > max) return text + " is outside [" + fmt(min) + ", " + fmt(max) + "]";
  return "";
}

Args::Args(std::string command, std::string synopsis, std::string description)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), description_(std::move(description)) {
  flag("--help", "show this help and exit");
  alias("-h", "--help");
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help) {
  specs_.emplace_back(name, Spec{value_name.empty() ? "VALUE" : value_name, help});
  return *this;
}
Args& Args::flag(const std::string& name, const std::string& help) {
  specs_.emplace_back(name, Spec{"", help});
  return *this;
}
Args& Args::positional(const std::string& name, const std::string& help, bool required) {
  positional_specs_.emplace_back(name, help);
  if (required) ++required_positionals_;
  return *this;
}
Args& Args::repeated_positional(const std::string& name, const std::string& help) {
  positional_specs_.emplace_back(name + "...", help);
  repeated_last_ = true;
  return *this;
}
Args& Args::alias(const std::string& short_name, const std::string& long_name) {
  aliases_[short_name] = long_name;
  return *this;
}
Args& Args::output(const std::string& value_name, const std::string& help) {
  return option("--output", value_name, help).alias("-o", "--output");
}

const Args::Spec* Args::spec(const std::string& name) const {
  for (const auto& [n, s] : specs_)
    if (n == name) return &s;
  return nullptr;
}

void Args::fail(const std::string& why) const {
  throw InputError(why + " (see " + command_ + " --help)");
}

bool Args::parse(const std::vector<std::string>& argv) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string arg = argv[i];
    if (arg.size() > 1 && arg[0] == '-' && !parse_double(arg)) {
      std::optional<std::string> inline_value;
      if (auto eq = arg.find('='); eq != std::string::npos && arg.rfind("--", 0) == 0) {
        inline_value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
      }
      if (auto a = aliases_.find(arg); a != aliases_.end()) arg = a->second;
      const Spec* s = spec(arg);
      if (!s) fail("unknown option " + arg);
      if (arg == "--help") {
        std::cout << help_text();
        return false;
      }
      if (s->value_name.empty()) {
        if (inline_value) fail(arg + " takes no value");
        values_[arg] = "true";
      } else if (inline_value) {
        values_[arg] = *inline_value;
      } else {
        if (i + 1 >= argv.size()) fail(arg + " needs a value (" + s->value_name + ")");
        values_[arg] = argv[++i];
      }
    } else {
      positionals_.push_back(arg);
    }
  }
  if (positionals_.size() < required_positionals_)
    fail("missing " + positional_specs_[positionals_.size()].first);
  if (!repeated_last_ && positionals_.size() > positional_specs_.size())
    fail("unexpected argument '" + positionals_.back() + "'");
  return true;
}

std::string Args::help_text() const {
  std::ostringstream out;
  out << "usage: " << command_ << " " << synopsis_ << "\n\n" << description_ << "\n";
  if (!positional_specs_.empty()) {
    out << "\narguments:\n";
    for (const auto& [n, h] : positional_specs_) out << "  " << n << "\n      " << h << "\n";
  }
  out << "\noptions:\n";
  for (const auto& [n, s] : specs_) {
    std::string shorts;
    for (const auto& [a, l] : aliases_)
      if (l == n) shorts += a + ", ";
    out << "  " << shorts << n << (s.value_name.empty() ? "" : " " + s.value_name) << "\n      " << s.help << "\n";
  }
  return out.str();
}

bool Args::has(const std::string& name) const { return values_.count(name) != 0; }

std::string Args::positional_at(std::size_t i) const { return i < positionals_.size() ? positionals_[i] : ""; }

std::string Args::str(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::optional<std::string> Args::opt_str(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<double> Args::opt_number(const std::string& name, double min, double max) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  if (const std::string why = number_problem(it->second, min, max); !why.empty()) fail(name + ": " + why);
  return parse_double(it->second);
}

double Args::number(const std::string& name, double fallback, double min, double max) const {
  return opt_number(name, min, max).value_or(fallback);
}

long long Args::integer(const std::string& name, long long fallback, long long min, long long max) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  auto v = parse_integer(it->second);
  if (!v) fail(name + ": '" + it->second + "' is not an integer");
  if (*v < min || *v > max)
    fail(name + ": " + it->second + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return *v;
}

std::vector<double> Args::numbers(const std::string& name, std::size_t min_count, std::size_t max_count, double min,
                                  double max) const {
  std::vector<double> out;
  auto it = values_.find(name);
  if (it == values_.end()) return out;
  // Every item between commas counts: "32," and "1,,2" have an empty one.
  const std::string& text = it->second;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) fail(name + ": empty item in '" + text + "' (comma-separated numbers, none left out)");
    auto v = parse_double(item);
    if (!v) fail(name + ": '" + item + "' in '" + it->second + "' is not a finite number");
    if (*v < min || *v > max) fail(name + ": " + item + " is outside [" + fmt(min) + ", " + fmt(max) + "]");
    out.push_back(*v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() < min_count || out.size() > max_count)
    fail(name + ": expected " + (min_count == max_count ? std::to_string(min_count)
                                                        : std::to_string(min_count) + " to " + std::to_string(max_count)) +
         " comma-separated numbers, got '" + it->second + "'");
  return out;
}

std::string Args::choice(const std::string& name, const std::string& fallback,
                         std::initializer_list<const char*> allowed) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  std::string list;
  for (const char* a : allowed) {
    if (it->second == a) return it->second;
    list += (list.empty() ? "" : "|") + std::string(a);
  }
  fail(name + ": '" + it->second + "' is not one of " + list);
}

bool Args::boolean(const std::string& name, bool fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& v = it->second;
  if (v == "true" || v == "1" || v == "yes") return true;
  if (v == "false" || v == "0" || v == "no") return false;
  fail(name + ": '" + v + "' is not true or false");
}

}  // namespace telenano::app
