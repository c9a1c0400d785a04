#include "app/gui/plot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <sstream>

#include "physics/core/json.hpp"
#include "physics/core/si_format.hpp"

namespace telenano::app::gui {

namespace {

// [SECTION] SI prefixes and tick labels -----------------------------------------

struct Prefix {
  double scale;
  const char* symbol;
};

// The prefix for values around `magnitude` (so that they read 1..999).
Prefix si_prefix(double magnitude) {
  static const Prefix prefixes[] = {{1e9, "G"},  {1e6, "M"},  {1e3, "k"},   {1, ""},      {1e-3, "m"},
                                    {1e-6, "µ"}, {1e-9, "n"}, {1e-12, "p"}, {1e-15, "f"}, {1e-18, "a"}};
  if (!(magnitude > 0) || !std::isfinite(magnitude)) return {1, ""};
  for (const Prefix& p : prefixes)
    if (magnitude >= p.scale * 0.9995) return p;
  return prefixes[std::size(prefixes) - 1];
}

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {
    // "-0.00" -> "0.00": a tick at zero has no sign.
    bool all_zero = true;
    for (char c : s.substr(1))
      if (c != '0' && c != '.') all_zero = false;
    if (all_zero) s = s.substr(1);
  }
  return s;
}

bool finite(double v) { return std::isfinite(v); }

// A CSV cell: the exact shortest text, empty for a gap (NaN).
std::string cell(double v) { return std::isfinite(v) ? json::format_number(v) : std::string(); }

std::string slug(const std::string& text) {
  std::string s;
  for (unsigned char c : text) {
    if (std::isalnum(c)) s += char(std::tolower(c));
    else if (!s.empty() && s.back() != '-') s += '-';
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  return s.empty() ? "plot" : s;
}

ImU32 with_alpha(ImU32 color, float alpha) {
  const ImU32 a = static_cast<ImU32>(std::clamp(alpha, 0.f, 1.f) * 255.f);
  return (color & ~IM_COL32_A_MASK) | (a << IM_COL32_A_SHIFT);
}

// Draw a polyline, dashed when asked (6 px on, 4 off, continued across vertices).
void stroke(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 color, float thickness, bool dashed) {
  if (pts.size() < 2) return;
  if (!dashed) {
    dl->AddPolyline(pts.data(), int(pts.size()), color, 0, thickness);
    return;
  }
  constexpr float on = 6.f, period = 10.f;
  float phase = 0.f;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const ImVec2 a = pts[i - 1], b = pts[i];
    const float dx = b.x - a.x, dy = b.y - a.y;
    const float len = std::sqrt(dx * dx + dy * dy);
    float t = 0.f;
    while (t < len) {
      const float in_period = std::fmod(phase + t, period);
      const float step = in_period < on ? std::min(on - in_period, len - t) : std::min(period - in_period, len - t);
      if (in_period < on) {
        const float u0 = t / len, u1 = (t + step) / len;
        dl->AddLine({a.x + dx * u0, a.y + dy * u0}, {a.x + dx * u1, a.y + dy * u1}, color, thickness);
      }
      t += std::max(step, 1e-3f);
    }
    phase = std::fmod(phase + len, period);
  }
}

}  // namespace

std::string si_text(double value, const std::string& unit, int decimals) {
  if (!std::isfinite(value)) return "-";
  const Prefix p = si_prefix(std::abs(value));
  return fixed(value / p.scale, decimals) + " " + p.symbol + unit;
}

AxisTicks axis_ticks(const PlotRange& range, const std::string& unit, int target_ticks) {
  AxisTicks t;
  if (!(range.span() > 0) || !finite(range.span())) return t;
  const double step = core::nice_step(range.span(), std::max(target_ticks, 1));
  // Units that take no SI prefix (percent, angles, plain numbers).
  const bool plain = unit.empty() || unit == "%" || unit == "1" || unit == "deg" || unit == "°";
  const Prefix p = plain ? Prefix{1, ""} : si_prefix(std::max(std::abs(range.min), std::abs(range.max)));
  const int decimals = std::clamp(int(-std::floor(std::log10(step / p.scale) + 1e-9)), 0, 9);
  const double first = std::ceil(range.min / step - 1e-9) * step;
  for (int i = 0; i < 200; ++i) {
    double v = first + i * step;
    if (v > range.max + 1e-9 * step) break;
    if (std::abs(v) < 1e-9 * step) v = 0;
    t.values.push_back(v);
    t.labels.push_back(fixed(v / p.scale, decimals) + (unit.empty() || unit == "1" ? "" : " " + std::string(p.symbol) + unit));
  }
  return t;
}

Plot::Plot(std::string title, PlotAxis x_axis, PlotAxis y_axis)
    : title_(std::move(title)), x_axis_(std::move(x_axis)), y_axis_(std::move(y_axis)) {}

void Plot::set_view(const PlotRange& x, const PlotRange& y) {
  x_view_ = x, y_view_ = y;
  follow = false, auto_fit_y = false;
}

ImVec2 Plot::to_screen(double x, double y) const {
  const double u = (x - x_view_.min) / x_view_.span(), v = (y - y_view_.min) / y_view_.span();
  return {float(data_rect_.x + u * (data_rect_.z - data_rect_.x)), float(data_rect_.w - v * (data_rect_.w - data_rect_.y))};
}

// [SECTION] Fitting -------------------------------------------------------------------

void Plot::fit(bool fit_x, bool fit_y) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (fit_x) {
    double lo = inf, hi = -inf;
    for (const auto& s : series)
      for (double x : s.x)
        if (finite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    if (lo > hi) lo = 0, hi = follow_window > 0 ? follow_window : 1;
    // Following: the last window of the data; until the data fill one, the
    // window starts with the data and they grow to the right.
    if (follow && follow_window > 0) {
      if (hi - lo > follow_window) lo = hi - follow_window;
      else hi = lo + follow_window;
    }
    if (!(hi > lo)) lo -= 0.5, hi += 0.5;
    x_view_ = {lo, hi};
  }
  if (fit_y) {
    double lo = inf, hi = -inf;
    for (const auto& s : series) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      for (std::size_t i = 0; i < n; ++i)
        if (finite(s.y[i]) && s.x[i] >= x_view_.min && s.x[i] <= x_view_.max) lo = std::min(lo, s.y[i]), hi = std::max(hi, s.y[i]);
    }
    if (lo > hi) lo = 0, hi = 1;
    if (!(hi > lo)) {
      const double pad = std::abs(hi) > 0 ? 0.1 * std::abs(hi) : 1e-12;
      lo -= pad, hi += pad;
    }
    const double pad = 0.06 * (hi - lo);
    y_view_ = {lo - pad, hi + pad};
  }
}

// [SECTION] Input ------------------------------------------------------------------------

void Plot::handle_input(const ImVec2& p0, const ImVec2& p1, bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const float w = std::max(p1.x - p0.x, 1.f), h = std::max(p1.y - p0.y, 1.f);
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 1.f)) {
    const ImVec2 d = io.MouseDelta;
    const double dx = -d.x / w * x_view_.span(), dy = d.y / h * y_view_.span();
    x_view_.min += dx, x_view_.max += dx;
    y_view_.min += dy, y_view_.max += dy;
    follow = false, auto_fit_y = false;
  }
  if (hovered && io.MouseWheel != 0) {
    const double factor = std::pow(0.85, double(io.MouseWheel));
    const double mx = x_view_.min + (io.MousePos.x - p0.x) / w * x_view_.span();
    const double my = y_view_.max - (io.MousePos.y - p0.y) / h * y_view_.span();
    if (!io.KeyCtrl) {
      x_view_ = {mx + (x_view_.min - mx) * factor, mx + (x_view_.max - mx) * factor};
      follow = false;
    }
    if (!io.KeyShift) {
      y_view_ = {my + (y_view_.min - my) * factor, my + (y_view_.max - my) * factor};
      auto_fit_y = false;
    }
  }
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) follow = true, auto_fit_y = true;
}

// [SECTION] Drawing ----------------------------------------------------------------------

void Plot::draw_series(ImDrawList* dl, const PlotSeries& s) const {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  if (n == 0) return;
  const float x0 = data_rect_.x, x1 = data_rect_.z;
  if (s.points) {
    // A scatter: at most ~6000 markers (every k-th point beyond that).
    const std::size_t stride = std::max<std::size_t>(1, n / 6000);
    for (std::size_t i = 0; i < n; i += stride) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      const ImVec2 p = to_screen(s.x[i], s.y[i]);
      dl->AddRectFilled({p.x - 1.5f, p.y - 1.5f}, {p.x + 1.5f, p.y + 1.5f}, s.color);
    }
    return;
  }
  // Lines. Monotonic x (time series): only the visible part, and per pixel
  // column the first, lowest, highest and last point (a min/max envelope
  // that keeps every spike at any zoom).
  const bool sorted = std::is_sorted(s.x.begin(), s.x.begin() + long(n));
  std::size_t begin = 0, end = n;
  if (sorted) {
    begin = std::size_t(std::lower_bound(s.x.begin(), s.x.begin() + long(n), x_view_.min) - s.x.begin());
    end = std::size_t(std::upper_bound(s.x.begin(), s.x.begin() + long(n), x_view_.max) - s.x.begin());
    begin = begin > 0 ? begin - 1 : 0;
    end = std::min(n, end + 1);
  }
  const double px_per_x = (x1 - x0) / x_view_.span();
  std::vector<ImVec2> pts;
  pts.reserve(std::min<std::size_t>(end - begin, 4 * std::size_t(x1 - x0 + 2)));
  auto flush = [&] {
    stroke(dl, pts, s.color, 1.6f, s.dashed);
    pts.clear();
  };
  long column = std::numeric_limits<long>::min();
  ImVec2 lo{0, 0}, hi{0, 0}, last{0, 0};
  bool open = false;
  auto close_column = [&] {
    if (!open) return;
    if (lo.y != hi.y) {
      // Lowest and highest in the order the data went (up then down or down then up).
      pts.push_back(lo.x <= hi.x ? lo : hi);
      pts.push_back(lo.x <= hi.x ? hi : lo);
    }
    pts.push_back(last);
    open = false;
  };
  for (std::size_t i = begin; i < end; ++i) {
    if (!finite(s.x[i]) || !finite(s.y[i])) {
      close_column();
      flush();
      column = std::numeric_limits<long>::min();
      continue;
    }
    const ImVec2 p = to_screen(s.x[i], s.y[i]);
    const long c = sorted ? long(std::floor((s.x[i] - x_view_.min) * px_per_x)) : long(i);
    if (c != column) {
      close_column();
      pts.push_back(p);
      column = c;
      lo = hi = last = p;
      open = true;
    } else {
      if (p.y < hi.y) hi = p;  // screen y grows downward: "hi" is the top
      if (p.y > lo.y) lo = p;
      last = p;
    }
  }
  close_column();
  flush();
}

void Plot::draw(const char* id, ImVec2 size) {
  ImGui::PushID(id);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  size.x = std::max(size.x, 120.f), size.y = std::max(size.y, 80.f);
  rect_ = {origin.x, origin.y, origin.x + size.x, origin.y + size.y};
  const ImGuiStyle& style = ImGui::GetStyle();
  const float line_h = ImGui::GetTextLineHeight();

  // Ranges first (auto-fit, follow), so ticks and margins use them.
  fit(follow, auto_fit_y);

  // Margins: the y labels' width on the left, one line for the x labels and
  // the axis names below, one for the title above.
  const AxisTicks yt = axis_ticks(y_view_, y_axis_.unit, std::max(2, int(size.y / 45)));
  float label_w = 0;
  for (const auto& l : yt.labels) label_w = std::max(label_w, ImGui::CalcTextSize(l.c_str()).x);
  const ImVec2 p0{origin.x + label_w + 10, origin.y + line_h + 8};
  const ImVec2 p1{origin.x + size.x - 8, origin.y + size.y - 2 * line_h - 6};
  data_rect_ = {p0.x, p0.y, std::max(p1.x, p0.x + 10), std::max(p1.y, p0.y + 10)};
  const AxisTicks xt = axis_ticks(x_view_, x_axis_.unit, std::max(2, int((p1.x - p0.x) / 90)));

  // The input area is the whole widget.
  ImGui::InvisibleButton("##plot", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  handle_input(p0, p1, hovered);
  if (hovered && ImGui::IsMouseReleased(ImGuiMouseButton_Right)) ImGui::OpenPopup("plot menu");

  // Frame, grid, ticks.
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text), dim = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  dl->AddRectFilled({rect_.x, rect_.y}, {rect_.z, rect_.w}, ImGui::GetColorU32(ImGuiCol_ChildBg), style.FrameRounding);
  dl->AddRectFilled(p0, {data_rect_.z, data_rect_.w}, IM_COL32(16, 18, 22, 255));
  const ImU32 grid = IM_COL32(255, 255, 255, 22);
  for (std::size_t i = 0; i < xt.values.size(); ++i) {
    const float x = to_screen(xt.values[i], 0).x;
    dl->AddLine({x, p0.y}, {x, data_rect_.w}, grid);
    const ImVec2 ts = ImGui::CalcTextSize(xt.labels[i].c_str());
    dl->AddText({std::clamp(x - ts.x / 2, rect_.x, rect_.z - ts.x), data_rect_.w + 2}, dim, xt.labels[i].c_str());
  }
  for (std::size_t i = 0; i < yt.values.size(); ++i) {
    const float y = to_screen(0, yt.values[i]).y;
    dl->AddLine({p0.x, y}, {data_rect_.z, y}, grid);
    const ImVec2 ts = ImGui::CalcTextSize(yt.labels[i].c_str());
    dl->AddText({p0.x - ts.x - 5, y - ts.y / 2}, dim, yt.labels[i].c_str());
  }
  if (y_view_.min < 0 && y_view_.max > 0) {
    const float y = to_screen(0, 0).y;
    dl->AddLine({p0.x, y}, {data_rect_.z, y}, IM_COL32(255, 255, 255, 60));
  }
  dl->AddRect(p0, {data_rect_.z, data_rect_.w}, IM_COL32(255, 255, 255, 50));
  // Title above; axis names under the x labels.
  dl->AddText({rect_.x + 6, rect_.y + 3}, text, title_.c_str());
  const std::string x_name = x_axis_.label + " [" + x_axis_.unit + "]";
  const ImVec2 xs = ImGui::CalcTextSize(x_name.c_str());
  dl->AddText({(p0.x + data_rect_.z - xs.x) / 2, data_rect_.w + line_h + 3}, dim, x_name.c_str());

  // Data, clipped to the data area.
  dl->PushClipRect(p0, {data_rect_.z, data_rect_.w}, true);
  for (const auto& m : markers) {
    if (m.x < x_view_.min || m.x > x_view_.max) continue;
    const float x = std::floor(to_screen(m.x, 0).x) + 0.5f;  // on a pixel: crisp
    dl->AddLine({x, p0.y}, {x, data_rect_.w}, with_alpha(m.color, 0.85f), 2.f);
    if (!m.label.empty()) dl->AddText({x + 3, data_rect_.w - line_h - 2}, m.color, m.label.c_str());
  }
  std::size_t points = 0;
  for (const auto& s : series) {
    draw_series(dl, s);
    points += std::min(s.x.size(), s.y.size());
  }
  if (points == 0) {
    const char* none = "no data yet";
    const ImVec2 ts = ImGui::CalcTextSize(none);
    dl->AddText({(p0.x + data_rect_.z - ts.x) / 2, (p0.y + data_rect_.w - ts.y) / 2}, dim, none);
  }
  dl->PopClipRect();

  // Legend: on the title's row when it fits there, else inside the data
  // area's top-right corner on a translucent box (one entry a line if needed).
  if (!series.empty()) {
    float row_w = 0, max_w = 0;
    for (const auto& sr : series) {
      const float w = ImGui::CalcTextSize(sr.name.c_str()).x + 30;
      row_w += w, max_w = std::max(max_w, w);
    }
    const float title_w = ImGui::CalcTextSize(title_.c_str()).x;
    const bool in_title_row = rect_.x + 6 + title_w + 16 + row_w <= data_rect_.z;
    const bool one_row = in_title_row || row_w <= data_rect_.z - p0.x - 12;
    float lx, ly;
    if (in_title_row) {
      lx = data_rect_.z - row_w, ly = rect_.y + 3;
    } else {
      const float box_w = one_row ? row_w + 6 : max_w + 6;
      const float box_h = one_row ? line_h + 6 : float(series.size()) * (line_h + 2) + 4;
      const ImVec2 b0{data_rect_.z - box_w - 4, p0.y + 4};
      dl->AddRectFilled(b0, {data_rect_.z - 4, b0.y + box_h}, IM_COL32(12, 14, 17, 150), 3);
      lx = b0.x + 4, ly = b0.y + 3;
    }
    for (const auto& sr : series) {
      const float cy = ly + line_h / 2;
      stroke(dl, {{lx, cy}, {lx + 20, cy}}, sr.color, 2.f, sr.dashed);
      dl->AddText({lx + 24, ly}, text, sr.name.c_str());
      if (one_row) lx += ImGui::CalcTextSize(sr.name.c_str()).x + 30;
      else ly += line_h + 2;
    }
  }

  // Hover read-out.
  if (hovered && !ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= p0.x && m.x <= data_rect_.z && m.y >= p0.y && m.y <= data_rect_.w) {
      const double x = x_view_.min + (m.x - p0.x) / (data_rect_.z - p0.x) * x_view_.span();
      const double y = y_view_.max - (m.y - p0.y) / (data_rect_.w - p0.y) * y_view_.span();
      ImGui::SetTooltip("%s = %s\n%s = %s\nwheel: zoom (Shift x, Ctrl y) · drag: pan\ndouble-click: fit · right-click: export",
                        x_axis_.label.c_str(), core::format_si(x, x_axis_.unit, 4).c_str(), y_axis_.label.c_str(),
                        core::format_si(y, y_axis_.unit, 4).c_str());
    }
  }

  if (ImGui::BeginPopup("plot menu")) {
    if (ImGui::MenuItem("Fit (double-click)")) follow = true, auto_fit_y = true;
    if (ImGui::MenuItem("Export CSV")) csv_request_ = export_path("csv");
    if (ImGui::MenuItem("Export PNG")) png_request_ = export_path("png");
    ImGui::EndPopup();
  }
  ImGui::PopID();
}

std::optional<std::string> Plot::take_csv_request() {
  auto r = std::move(csv_request_);
  csv_request_.reset();
  return r;
}

std::optional<std::string> Plot::take_png_request() {
  auto r = std::move(png_request_);
  png_request_.reset();
  return r;
}

std::string Plot::export_path(const char* extension) const {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return export_dir + "/" + slug(title_) + "-" + stamp + "." + extension;
}

// [SECTION] CSV -------------------------------------------------------------------------

std::string Plot::csv() const {
  std::ostringstream out;
  const std::string x_column = x_axis_.label + "_" + x_axis_.unit;
  bool shared_x = !series.empty();
  for (const auto& s : series) shared_x = shared_x && s.x == series.front().x && s.y.size() == s.x.size();
  if (shared_x) {
    out << x_column;
    for (const auto& s : series) out << ',' << s.csv_name;
    out << '\n';
    for (std::size_t i = 0; i < series.front().x.size(); ++i) {
      out << cell(series.front().x[i]);
      for (const auto& s : series) out << ',' << cell(s.y[i]);
      out << '\n';
    }
  } else {
    out << "series," << x_column << ',' << y_axis_.label << "_" << y_axis_.unit << '\n';
    for (const auto& s : series)
      for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
        out << s.csv_name << ',' << cell(s.x[i]) << ',' << cell(s.y[i]) << '\n';
  }
  return out.str();
}

}  // namespace telenano::app::gui
