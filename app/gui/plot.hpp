// The app's one plotting widget (ImPlot is not packaged): drawn on an
// ImDrawList, so it runs in any ImGui frame, with or without GL.
//  - axes with SI ticks (1-2-5 steps, "µN", "nm" prefixes at the edge);
//  - several series (lines, dashed lines or points) with a legend;
//  - event markers (vertical lines, e.g. contact);
//  - pan (left drag), zoom (wheel: both axes; Shift: x only; Ctrl: y only),
//    double-click returns to auto-fit (and "follow", for time plots);
//  - a right-click menu: auto-fit, export CSV, export PNG.
// Series hold SI values; the plot chooses the display prefix.
//
//   gui::Plot plot("forces", {"t", "s"}, {"F", "N"});
//   plot.series = {{"F_m", "F_m_N", kRed, t, F_m}, {"α_f·F_s", "alpha_f_F_s_N", kBlue, t, F_s}};
//   plot.draw("##forces", {600, 250});
//   if (auto png = plot.take_png_request()) app.screenshot(*png, plot.rect());
#pragma once

#include <imgui.h>

#include <optional>
#include <string>
#include <vector>

namespace telenano::app::gui {

struct PlotAxis {
  std::string label;  // "t", "F", "h"
  std::string unit;   // SI unit symbol: "s", "N", "m"
};

struct PlotSeries {
  std::string name;      // legend text (UTF-8)
  std::string csv_name;  // CSV column, with its unit: "F_m_N"
  ImU32 color = IM_COL32(255, 255, 255, 255);
  std::vector<double> x, y;  // SI
  bool dashed = false;
  bool points = false;       // markers instead of a line (e.g. F(h) scatter)
};

struct PlotMarker {
  double x = 0;
  ImU32 color = IM_COL32(255, 160, 40, 255);
  std::string label;  // drawn at the top (may be empty)
};

struct PlotRange {
  double min = 0, max = 1;
  double span() const { return max - min; }
};

// Tick positions and labels for a range: a 1-2-5 step giving about
// `target_ticks` intervals, labels with the prefix of the range's magnitude.
struct AxisTicks {
  std::vector<double> values;
  std::vector<std::string> labels;
};
AxisTicks axis_ticks(const PlotRange& range, const std::string& unit, int target_ticks);
// A value with the prefix of its magnitude, as the axes write it: "62.5 nm".
std::string si_text(double value, const std::string& unit, int decimals = 1);

class Plot {
 public:
  Plot(std::string title, PlotAxis x_axis, PlotAxis y_axis);

  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  // Time plots: when following, the x range is the last `follow_window` of
  // the data (0: auto-fit all). Panning or zooming stops following.
  double follow_window = 0;
  bool follow = true;
  bool auto_fit_y = true;

  // Draw at the cursor position; `id` must be unique in the window.
  void draw(const char* id, ImVec2 size);

  // Set by the right-click menu, read once by the owner.
  std::optional<std::string> take_csv_request();
  std::optional<std::string> take_png_request();
  // The CSV text: shared x -> one x column and one per series; otherwise
  // a long table series,x,y. Header names carry the units.
  std::string csv() const;

  // The widget's screen rectangle and the data area inside it (last draw).
  ImVec4 rect() const { return rect_; }
  ImVec4 data_rect() const { return data_rect_; }
  PlotRange x_view() const { return x_view_; }
  PlotRange y_view() const { return y_view_; }
  void set_view(const PlotRange& x, const PlotRange& y);
  const std::string& title() const { return title_; }
  void set_labels(std::string title, PlotAxis x_axis, PlotAxis y_axis) {
    title_ = std::move(title), x_axis_ = std::move(x_axis), y_axis_ = std::move(y_axis);
  }
  // Where exports go (folder); file names come from the title.
  std::string export_dir = "out";

  // Screen position of a data point in the last draw.
  ImVec2 to_screen(double x, double y) const;

 private:
  void fit(bool x, bool y);
  void handle_input(const ImVec2& p0, const ImVec2& p1, bool hovered);
  void draw_series(ImDrawList* dl, const PlotSeries& s) const;
  std::string export_path(const char* extension) const;

  std::string title_;
  PlotAxis x_axis_, y_axis_;
  PlotRange x_view_, y_view_;
  ImVec4 rect_{0, 0, 0, 0}, data_rect_{0, 0, 0, 0};
  std::optional<std::string> csv_request_, png_request_;
};

}  // namespace telenano::app::gui
