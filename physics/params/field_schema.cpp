#include "physics/params/field_schema.hpp"

#include <algorithm>

#include "physics/core/json.hpp"

namespace telenano::physics {

std::string bounds_text(double min, double max) {
  return "[" + json::format_number(min) + ", " + json::format_number(max) + "]";
}

std::string range_text(double min, double max, const char* unit) { return bounds_text(min, max) + " " + unit; }

std::string range_text(const NumberField& f) { return range_text(f.min, f.max, f.unit); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string did_you_mean(std::string_view key, const std::vector<std::string_view>& known) {
  std::string_view best;
  std::size_t best_d = 1000;
  for (std::string_view k : known) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best_d <= 4 ? "; did you mean '" + std::string(best) + "'?" : "";
}

std::string fields_markdown(const std::vector<NumberField>& fields) {
  std::string out = "| key | unit | range | meaning |\n|---|---|---|---|\n";
  for (const NumberField& f : fields)
    out += std::string("| `") + f.key + "` | " + f.unit + " | " + bounds_text(f.min, f.max) + " | " + f.doc + " |\n";
  return out;
}

}  // namespace telenano::physics
