// The plots' own rasteriser (app/edge/canvas, bitmap_font) and the plots
// drawn with it (app/edge/line_plot): coverage that adds up to the shapes'
// areas, crisp whole-pixel edges, strokes that do not darken where they
// overlap, the clip, non-finite input ignored, and a font whose glyphs are
// all different and stay in their boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "app/edge/bitmap_font.hpp"
#include "app/edge/canvas.hpp"
#include "app/edge/line_plot.hpp"
#include "app/edge/png_file.hpp"
#include "tests/io/io_test_util.hpp"

using namespace telenano;
using edge::Canvas;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Ink of black on white: the sum over pixels of how far each is from white
// (1 = a fully covered pixel), i.e. the area the shapes were given.
double ink(const Canvas& c, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = c.width();
  if (y1 < 0) y1 = c.height();
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += (255 - double(c.at(x, y) & 0xff)) / 255.0;
  return sum;
}

// The bounding box of every non-white pixel: x0, y0, x1, y1 (exclusive); x0 > x1 when none.
std::vector<int> inked_box(const Canvas& c) {
  std::vector<int> box = {c.width(), c.height(), 0, 0};
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x)
      if (c.at(x, y) != 0xffffff)
        box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x + 1), std::max(box[3], y + 1)};
  return box;
}

}  // namespace

// A horizontal 2-pixel line on a pixel boundary covers its two rows fully and
// the rows beside not at all; its ink is its area, 2 x length plus the two
// round caps (a disc of radius 1, pi). Tolerance 0.1 px^2: the one-pixel
// ramp estimates a curved edge's coverage to within ~1/12 px^2 per cap.
TEST(Canvas, AHorizontalLineCoversItsAreaAndIsCrisp) {
  Canvas c(40, 20, 0xffffff);
  c.line(5, 10, 35, 10, 2.0, 0x000000);
  EXPECT_EQ(c.at(20, 9), 0x000000u);
  EXPECT_EQ(c.at(20, 10), 0x000000u);
  EXPECT_EQ(c.at(20, 8), 0xffffffu);
  EXPECT_EQ(c.at(20, 11), 0xffffffu);
  EXPECT_NEAR(ink(c), 2 * 30 + kPi, 0.1 * 2);
}

// Anti-aliasing does not depend on the direction: the same line at 30 degrees
// has the same ink within 1 % (a staircase without coverage would be off by
// the pixels its steps add or drop).
TEST(Canvas, ALineHasTheSameInkAtAnyAngle) {
  Canvas flat(80, 80, 0xffffff), slanted(80, 80, 0xffffff);
  const double len = 50, a = kPi / 6;
  flat.line(15, 40, 15 + len, 40, 2.0, 0x000000);
  slanted.line(15, 20, 15 + len * std::cos(a), 20 + len * std::sin(a), 2.0, 0x000000);
  EXPECT_NEAR(ink(slanted), ink(flat), 0.01 * ink(flat));
}

// A disc of radius 10 has the ink pi r^2 within 0.5 % (see above: the ramp's
// error is of order the circumference / 12r, ~0.3 px^2 here).
TEST(Canvas, ADiscHasTheAreaOfACircle) {
  Canvas c(40, 40, 0xffffff);
  c.disc(20.3, 19.6, 10, 0x000000);
  EXPECT_NEAR(ink(c), kPi * 100, 0.005 * kPi * 100);
  EXPECT_EQ(c.at(20, 19), 0x000000u);
  EXPECT_EQ(c.at(20, 5), 0xffffffu);
}

// A rectangle on whole pixels fills exactly its pixels; one on half pixels
// gives its edge pixels half the colour.
TEST(Canvas, RectanglesAreFilledByArea) {
  Canvas c(20, 20, 0xffffff);
  c.fill_rect(2, 3, 6, 8, 0x000000);
  EXPECT_DOUBLE_EQ(ink(c), 20.0);
  EXPECT_EQ(c.at(2, 3), 0x000000u);
  EXPECT_EQ(c.at(6, 3), 0xffffffu);
  Canvas h(20, 20, 0xffffff);
  h.fill_rect(2.5, 3, 6.5, 4, 0x000000);
  EXPECT_EQ(h.at(2, 3), 0x808080u);  // 255 - 0.5 * 255 rounded
  EXPECT_EQ(h.at(3, 3), 0x000000u);
  EXPECT_NEAR(ink(h), 4.0, 0.01);
}

// Shapes in one layer are one stroke: a pixel gets its largest coverage, so
// a segment drawn twice (a polyline's joint) is not darker than drawn once;
// outside a layer the partial edge pixels darken.
TEST(Canvas, ALayerDoesNotDarkenWhereItsShapesOverlap) {
  Canvas once(30, 30, 0xffffff), twice(30, 30, 0xffffff), unlayered(30, 30, 0xffffff);
  once.line(3, 4, 25, 21, 2.0, 0x000000);
  twice.begin_layer();
  twice.line(3, 4, 25, 21, 2.0, 0x000000);
  twice.line(3, 4, 25, 21, 2.0, 0x000000);
  twice.end_layer(0x000000);
  unlayered.line(3, 4, 25, 21, 2.0, 0x000000);
  unlayered.line(3, 4, 25, 21, 2.0, 0x000000);
  EXPECT_EQ(twice.pixels(), once.pixels());
  EXPECT_GT(ink(unlayered), ink(once) + 1.0);
}

// Nothing is drawn outside the clip; NaN, infinite and huge coordinates draw
// nothing (and cost nothing: the loops are bounded by the canvas).
TEST(Canvas, TheClipAndNonFiniteInputAreRespected) {
  Canvas c(30, 30, 0xffffff);
  c.set_clip(10, 10, 20, 20);
  c.line(0, 15, 30, 15, 3.0, 0x000000);
  c.disc(15, 5, 8, 0x000000);
  EXPECT_EQ(inked_box(c), (std::vector<int>{10, 10, 20, 17}));
  Canvas n(30, 30, 0xffffff);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  n.line(nan, 3, 20, 20, 2.0, 0x000000);
  n.line(3, 3, inf, 20, 2.0, 0x000000);
  n.disc(10, 10, nan, 0x000000);
  n.fill_rect(-inf, 0, 5, 5, 0x000000);
  n.line(1e300, 1e300, 2e300, 2e300, 2.0, 0x000000);
  EXPECT_EQ(inked_box(n)[0], 30) << "something was drawn";
}

// Every printable ASCII character, µ and ° has a glyph of its own (none falls
// back to '?' but '?'), and the ten digits are all different.
TEST(BitmapFont, EveryPrintableCharacterHasItsOwnGlyph) {
  auto picture = [](const std::string& s) {
    Canvas c(20, 20, 0xffffff);
    edge::draw_text(c, 2, 12, s, 1.0, 0x000000);
    return c.pixels();
  };
  const auto question = picture("?");
  std::set<std::vector<std::uint8_t>> seen;
  for (char ch = '!'; ch <= '~'; ++ch) {
    const auto p = picture(std::string(1, ch));
    if (ch != '?') {
      EXPECT_NE(p, question) << "'" << ch << "' has no glyph";
    }
    EXPECT_TRUE(seen.insert(p).second) << "'" << ch << "' looks like another character";
  }
  EXPECT_NE(picture("\u00b5"), question);
  EXPECT_NE(picture("\u00b0"), question);
  EXPECT_EQ(picture("\xff"), question);  // not UTF-8: drawn as '?'
  EXPECT_EQ(picture("\u20ac"), question);  // a character the font has not
}

// Text stays in its box: x to x + text_width, cap height above the baseline,
// two cells of descender below it, which only g, j, p, q, y, ',' ... use.
// Digits are 5 cells and one cell of gap, so "0123456789" is 59 cells.
TEST(BitmapFont, TextStaysInItsBox) {
  EXPECT_DOUBLE_EQ(edge::text_width("0123456789", 2.0), 59 * 2.0);
  EXPECT_DOUBLE_EQ(edge::text_width("", 2.0), 0.0);
  const double s = 2.0, x = 5, base = 30;
  for (const std::string& text : std::vector<std::string>{"Height [nm]", "gypsum, quay", "t [s] 0.25 -1e-09 \u00b5m"}) {
    Canvas c(300, 50, 0xffffff);
    const double end = edge::draw_text(c, x, base, text, s, 0x000000);
    EXPECT_DOUBLE_EQ(end, x + edge::text_width(text, s));
    const auto box = inked_box(c);
    EXPECT_GE(box[0], int(x)) << text;
    EXPECT_LE(box[2], int(std::ceil(end))) << text;
    EXPECT_GE(box[1], int(base - edge::kFontCapCells * s)) << text;
    EXPECT_LE(box[3], int(base + 2 * s)) << text;
  }
  Canvas upper(100, 50, 0xffffff), lower(100, 50, 0xffffff);
  edge::draw_text(upper, 5, 30, "Hamster", 2.0, 0x000000);
  edge::draw_text(lower, 5, 30, "gyp", 2.0, 0x000000);
  EXPECT_EQ(inked_box(upper)[3], 30) << "no descender, so nothing below the baseline";
  EXPECT_EQ(inked_box(lower)[3], 34);
}

// A plot written with them: the PNG has the asked size, the series' colour
// is drawn where its data are (a sine's crest and trough in the plot's
// upper and lower part), and the title, tick labels and legend put dark
// text where they belong.
TEST(LinePlot, TheSeriesAndTextAreWhereTheyBelong) {
  test_util::ScratchDir dir;
  edge::PlotSeries sine{{}, {}, "sine", 0xd62728};
  for (int i = 0; i <= 200; ++i) sine.x.push_back(i / 200.0), sine.y.push_back(std::sin(2 * kPi * i / 200.0));
  const std::string file = dir.file("plot.png");
  edge::write_plot_png(file, {edge::PlotPanel{"a sine", "t [s]", "[V]", {sine}}}, 600, 300);
  const core::Image img = edge::read_png(file);
  ASSERT_EQ(img.width, 600);
  ASSERT_EQ(img.height, 300);
  auto red = [&](int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return p[0] > 150 && p[1] < 100 && p[2] < 100;
  };
  auto dark = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += img.at(x, y)[0] < 100;
    return n;
  };
  // The plot spans x 90..580 and y 28..258 (the margins of line_plot.cpp);
  // the crest at t = 0.25 is 5 % below the top (the y padding), the trough
  // at t = 0.75 5 % above the bottom.
  const int crest_x = 90 + int(0.25 * 490), trough_x = 90 + int(0.75 * 490);
  int crest_y = -1, trough_y = -1;
  for (int y = 28; y < 258; ++y) {
    if (crest_y < 0 && red(crest_x, y)) crest_y = y;
    if (red(trough_x, y)) trough_y = y;
  }
  EXPECT_NEAR(crest_y, 28 + 0.05 / 1.1 * 230, 3);
  EXPECT_NEAR(trough_y, 258 - 0.05 / 1.1 * 230, 3);
  EXPECT_GT(dark(90, 4, 200, 20), 20) << "no title";
  EXPECT_GT(dark(90, 260, 580, 276), 20) << "no x tick labels";
  EXPECT_GT(dark(30, 28, 85, 258), 20) << "no y tick labels";
  int legend_red = 0;
  for (int y = 8; y < 20; ++y)
    for (int x = 450; x < 580; ++x) legend_red += red(x, y);
  EXPECT_GT(legend_red, 20) << "no legend swatch";
}
