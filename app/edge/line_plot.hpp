// Small line plots to PNG (app/edge/canvas and bitmap_font, libpng file): stacked panels sharing nothing
// but the width, each with its axes, "nice" ticks, labels and a legend.
// Used by `telenano teleop --plot` for the scenario figures of docs/haptics.md.
#pragma once

#include <string>
#include <vector>

namespace telenano::edge {

struct PlotSeries {
  std::vector<double> x, y;
  std::string label;
  unsigned rgb = 0x1f77b4;  // colour as 0xRRGGBB
  bool dashed = false;
  bool points = false;      // markers instead of a line
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

// Writes the panels stacked top to bottom; telenano::FileError when the file
// cannot be written. Empty series are skipped.
void write_plot_png(const std::string& path, const std::vector<PlotPanel>& panels, int width = 900,
                    int panel_height = 260);

}  // namespace telenano::edge
