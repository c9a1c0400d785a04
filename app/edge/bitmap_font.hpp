// Text for the plots (app/edge/line_plot) from a small built-in bitmap font:
// printable ASCII plus µ and °, each glyph a grid of cells 7 rows above the
// baseline and 2 below (descenders), 1 to 5 cells wide (proportional; the
// digits all 5 wide so tick labels line up). A glyph is drawn at `scale`
// pixels a cell: every lit cell as a square, and two diagonal neighbours whose
// shared sides are dark joined by a thin anti-aliased stroke, so slopes are
// smooth at any scale. Bytes that are not a glyph draw as '?'.
#pragma once

#include <string_view>

#include "app/edge/canvas.hpp"

namespace telenano::edge {

// Cap height in cells (the baseline is the bottom of row 7).
inline constexpr int kFontCapCells = 7;

// Width in pixels of `utf8` at `scale` (advances, with the one-cell gaps).
double text_width(std::string_view utf8, double scale);

// Draws `utf8` with its left edge at x and its baseline at y; returns the x
// after the last glyph.
double draw_text(Canvas& canvas, double x, double baseline_y, std::string_view utf8, double scale, unsigned rgb);

}  // namespace telenano::edge
