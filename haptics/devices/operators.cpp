#include "haptics/devices/operators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "physics/core/error.hpp"
#include "physics/core/file_read.hpp"
#include "physics/core/json.hpp"

namespace telenano::haptics {

namespace {

// 0 -> 1 smoothly (half cosine) as u goes 0 -> 1.
double smooth_step(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(std::numbers::pi * u);
}

bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

// ---- Built-in shapes --------------------------------------------------------

const char* shape_name(BuiltinProfile::Shape shape) {
  switch (shape) {
    case BuiltinProfile::Shape::PressHoldRelease: return "press-hold-release";
    case BuiltinProfile::Shape::Ramp: return "ramp";
    case BuiltinProfile::Shape::Sine: return "sine";
  }
  return "?";
}

BuiltinProfile parse_builtin_profile(const std::string& text, BuiltinProfile p) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) parts.push_back(trim(part));
  const std::string name = parts.empty() ? "" : parts[0];
  if (name == "press-hold-release")
    p.shape = BuiltinProfile::Shape::PressHoldRelease;
  else if (name == "ramp")
    p.shape = BuiltinProfile::Shape::Ramp;
  else if (name == "sine")
    p.shape = BuiltinProfile::Shape::Sine;
  else
    throw InputError("unknown built-in operator '" + name + "' (expected press-hold-release, ramp or sine)");
  struct Key {
    const char* name;
    double* field;
    double min, max;
  };
  const Key keys[] = {{"peak_N", &p.peak_N, -100, 100},   {"start_s", &p.start_s, 0, 1e4},
                      {"rise_s", &p.rise_s, 1e-3, 1e4},   {"hold_s", &p.hold_s, 0, 1e4},
                      {"fall_s", &p.fall_s, 1e-3, 1e4},   {"period_s", &p.period_s, 1e-3, 1e4},
                      {"offset_N", &p.offset_N, -100, 100}};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const auto eq = parts[i].find('=');
    const std::string key = parts[i].substr(0, eq);
    const Key* k = std::find_if(std::begin(keys), std::end(keys), [&](const Key& c) { return key == c.name; });
    double value = 0;
    if (eq == std::string::npos || k == std::end(keys) || !parse_number(parts[i].substr(eq + 1), value))
      throw InputError("built-in operator '" + name + "': bad parameter '" + parts[i] +
                       "' (expected key=number with key one of peak_N, start_s, rise_s, hold_s, fall_s, "
                       "period_s, offset_N)");
    if (value < k->min || value > k->max)
      throw InputError("built-in operator '" + name + "': " + key + " = " + parts[i].substr(eq + 1) +
                       " is outside [" + json::format_number(k->min) + ", " + json::format_number(k->max) + "]");
    *k->field = value;
  }
  return p;
}

// ---- Scripted operator ------------------------------------------------------

ScriptedOperator::ScriptedOperator(const BuiltinProfile& profile) : tabulated_(false), profile_(profile) {}

ScriptedOperator::ScriptedOperator(std::vector<double> t_s, std::vector<double> F_N)
    : tabulated_(true), t_s_(std::move(t_s)), F_N_(std::move(F_N)) {
  if (t_s_.empty() || t_s_.size() != F_N_.size()) throw InputError("operator script: needs matching, non-empty t_s and F_N");
  for (std::size_t i = 1; i < t_s_.size(); ++i)
    if (!(t_s_[i] > t_s_[i - 1])) throw InputError("operator script: t_s must increase strictly");
}

double ScriptedOperator::force_N(double t_s, double, double) noexcept { return force_at(t_s); }

double ScriptedOperator::force_at(double t) noexcept {
  if (tabulated_) {
    const std::size_t n = t_s_.size();
    if (t <= t_s_.front()) return F_N_.front();
    if (t >= t_s_.back()) return F_N_.back();
    // Move the cursor to the interval [i, i+1] holding t (amortized O(1)).
    if (cursor_ >= n - 1 || t < t_s_[cursor_]) cursor_ = 0;
    while (cursor_ + 1 < n - 1 && t >= t_s_[cursor_ + 1]) ++cursor_;
    const double u = (t - t_s_[cursor_]) / (t_s_[cursor_ + 1] - t_s_[cursor_]);
    return F_N_[cursor_] + u * (F_N_[cursor_ + 1] - F_N_[cursor_]);
  }
  const BuiltinProfile& p = profile_;
  const double tau = t - p.start_s;
  if (tau < 0) return 0.0;
  switch (p.shape) {
    case BuiltinProfile::Shape::PressHoldRelease:
      if (tau < p.rise_s) return p.peak_N * smooth_step(tau / p.rise_s);
      if (tau < p.rise_s + p.hold_s) return p.peak_N;
      return p.peak_N * (1.0 - smooth_step((tau - p.rise_s - p.hold_s) / p.fall_s));
    case BuiltinProfile::Shape::Ramp:
      return p.peak_N * std::min(1.0, tau / p.rise_s);
    case BuiltinProfile::Shape::Sine:
      return p.offset_N + p.peak_N * std::sin(2.0 * std::numbers::pi * tau / p.period_s);
  }
  return 0.0;
}

double ScriptedOperator::end_s() const noexcept {
  if (tabulated_) return t_s_.back();
  switch (profile_.shape) {
    case BuiltinProfile::Shape::PressHoldRelease: return profile_.start_s + profile_.rise_s + profile_.hold_s + profile_.fall_s;
    case BuiltinProfile::Shape::Ramp: return profile_.start_s + profile_.rise_s;
    case BuiltinProfile::Shape::Sine: return profile_.start_s + profile_.period_s;
  }
  return 0.0;
}

ScriptedOperator read_operator_csv(const std::string& path) {
  // t_s,F_N rows at 1 kHz for over half an hour fit in 64 MiB.
  const std::string text = core::read_input_text(path, 64u << 20, "operator script");
  std::vector<double> t_s, F_N;
  std::size_t offset = 0;
  bool header_seen = false;
  while (offset < text.size()) {
    std::size_t end = text.find('\n', offset);
    if (end == std::string::npos) end = text.size();
    const std::string line = trim(text.substr(offset, end - offset));
    const std::size_t line_offset = offset;
    offset = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    const std::string a = comma == std::string::npos ? line : trim(line.substr(0, comma));
    const std::string b = comma == std::string::npos ? "" : trim(line.substr(comma + 1));
    if (!header_seen) {
      if (a != "t_s" || b != "F_N") throw FileError(path, line_offset, "expected the header row 't_s,F_N'");
      header_seen = true;
      continue;
    }
    double t = 0, f = 0;
    if (comma == std::string::npos || !parse_number(a, t) || !parse_number(b, f))
      throw FileError(path, line_offset, "expected two finite numbers 't_s,F_N', got '" + line.substr(0, 80) + "'");
    if (!t_s.empty() && !(t > t_s.back()))
      throw FileError(path, line_offset, "t_s must increase strictly (" + a + " after " + json::format_number(t_s.back()) + ")");
    if (std::abs(f) > 1e3) throw FileError(path, line_offset, "F_N = " + b + " is beyond +-1000 N");
    t_s.push_back(t);
    F_N.push_back(f);
  }
  if (!header_seen) throw FileError(path, 0, "empty operator script (expected the header row 't_s,F_N')");
  if (t_s.empty()) throw FileError(path, text.size(), "no samples after the header row");
  return ScriptedOperator(std::move(t_s), std::move(F_N));
}

// ---- Spring operator --------------------------------------------------------

SpringOperator::SpringOperator(double stiffness_N_per_m, double damping_N_s_per_m, double max_force_N)
    : k_(stiffness_N_per_m), c_(damping_N_s_per_m), max_(max_force_N) {
  if (!(k_ >= 0) || !(c_ >= 0) || !(max_ > 0)) throw InputError("spring operator: needs k >= 0, c >= 0, max force > 0");
}

double SpringOperator::force_N(double, double x_m, double v_m_per_s) noexcept {
  const double f = k_ * (cursor_m_ - x_m) - c_ * v_m_per_s;
  return std::isfinite(f) ? std::clamp(f, -max_, max_) : 0.0;
}

}  // namespace telenano::haptics
