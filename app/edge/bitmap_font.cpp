#include "app/edge/bitmap_font.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace telenano::edge {

namespace {

// The glyphs: rows top to bottom separated by spaces, '#' a lit cell, 7 rows
// (cap height) or 9 (with descenders); every row of a glyph the same width.
struct GlyphText {
  char32_t code;
  const char* rows;
};

constexpr GlyphText kGlyphs[] = {
    {U' ', "... ... ... ... ... ... ..."},
    {U'!', "# # # # # . #"},
    {U'"', "#.# #.# ... ... ... ... ..."},
    {U'#', ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#."},
    {U'$', "..#.. .#### #.#.. .###. ..#.# ####. ..#.."},
    {U'%', "##... ##..# ...#. ..#.. .#... #..## ...##"},
    {U'&', ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#"},
    {U'\'', "# # . . . . ."},
    {U'(', "..# .#. #.. #.. #.. .#. ..#"},
    {U')', "#.. .#. ..# ..# ..# .#. #.."},
    {U'*', "..... ..#.. #.#.# .###. #.#.# ..#.. ....."},
    {U'+', "..... ..#.. ..#.. ##### ..#.. ..#.. ....."},
    {U',', ".. .. .. .. .. .# .# #. .."},
    {U'-', ".... .... .... #### .... .... ...."},
    {U'.', ". . . . . . #"},
    {U'/', "....# ....# ...#. ..#.. .#... #.... #...."},
    {U'0', ".###. #...# #..## #.#.# ##..# #...# .###."},  // slashed: not O
    {U'1', "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'2', ".###. #...# ....# ...#. ..#.. .#... #####"},
    {U'3', "##### ...#. ..#.. ...#. ....# #...# .###."},
    {U'4', "...#. ..##. .#.#. #..#. ##### ...#. ...#."},
    {U'5', "##### #.... ####. ....# ....# #...# .###."},
    {U'6', "..##. .#... #.... ####. #...# #...# .###."},
    {U'7', "##### ....# ...#. ..#.. .#... .#... .#..."},
    {U'8', ".###. #...# #...# .###. #...# #...# .###."},
    {U'9', ".###. #...# #...# .#### ....# ...#. .##.."},
    {U':', ". . # . . . #"},
    {U';', ".. .. .# .. .. .. .# #. .."},
    {U'<', "...# ..#. .#.. #... .#.. ..#. ...#"},
    {U'=', "..... ..... ##### ..... ##### ..... ....."},
    {U'>', "#... .#.. ..#. ...# ..#. .#.. #..."},
    {U'?', ".###. #...# ....# ...#. ..#.. ..... ..#.."},
    {U'@', ".###. #...# #.### #.#.# #.### #.... .####"},
    {U'A', ".###. #...# #...# ##### #...# #...# #...#"},
    {U'B', "####. #...# #...# ####. #...# #...# ####."},
    {U'C', ".###. #...# #.... #.... #.... #...# .###."},
    {U'D', "####. #...# #...# #...# #...# #...# ####."},
    {U'E', "##### #.... #.... ####. #.... #.... #####"},
    {U'F', "##### #.... #.... ####. #.... #.... #...."},
    {U'G', ".###. #...# #.... #.### #...# #...# .####"},
    {U'H', "#...# #...# #...# ##### #...# #...# #...#"},
    {U'I', "### .#. .#. .#. .#. .#. ###"},
    {U'J', "..### ...#. ...#. ...#. ...#. #..#. .##.."},
    {U'K', "#...# #..#. #.#.. ##... #.#.. #..#. #...#"},
    {U'L', "#.... #.... #.... #.... #.... #.... #####"},
    {U'M', "#...# ##.## #.#.# #.#.# #...# #...# #...#"},
    {U'N', "#...# #...# ##..# #.#.# #..## #...# #...#"},
    {U'O', ".###. #...# #...# #...# #...# #...# .###."},
    {U'P', "####. #...# #...# ####. #.... #.... #...."},
    {U'Q', ".###. #...# #...# #...# #.#.# #..#. .##.#"},
    {U'R', "####. #...# #...# ####. #.#.. #..#. #...#"},
    {U'S', ".#### #.... #.... .###. ....# ....# ####."},
    {U'T', "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.."},
    {U'U', "#...# #...# #...# #...# #...# #...# .###."},
    {U'V', "#...# #...# #...# #...# #...# .#.#. ..#.."},
    {U'W', "#...# #...# #...# #.#.# #.#.# #.#.# .#.#."},
    {U'X', "#...# #...# .#.#. ..#.. .#.#. #...# #...#"},
    {U'Y', "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.."},
    {U'Z', "##### ....# ...#. ..#.. .#... #.... #####"},
    {U'[', "### #.. #.. #.. #.. #.. ###"},
    {U'\\', "#.... #.... .#... ..#.. ...#. ....# ....#"},
    {U']', "### ..# ..# ..# ..# ..# ###"},
    {U'^', "..#.. .#.#. #...# ..... ..... ..... ....."},
    {U'_', "..... ..... ..... ..... ..... ..... ..... #####"},
    {U'`', "#. .# .. .. .. .. .."},
    {U'a', "..... ..... .###. ....# .#### #...# .####"},
    {U'b', "#.... #.... ####. #...# #...# #...# ####."},
    {U'c', ".... .... .### #... #... #... .###"},
    {U'd', "....# ....# .#### #...# #...# #...# .####"},
    {U'e', "..... ..... .###. #...# ##### #.... .###."},
    {U'f', "..## .#.. .#.. ###. .#.. .#.. .#.."},
    {U'g', "..... ..... .#### #...# #...# #...# .#### ....# .###."},
    {U'h', "#.... #.... #.##. ##..# #...# #...# #...#"},
    {U'i', "# . # # # # #"},
    {U'j', "..# ... ..# ..# ..# ..# ..# ..# ##."},
    {U'k', "#... #... #..# #.#. ##.. #.#. #..#"},
    {U'l', "##. .#. .#. .#. .#. .#. ###"},
    {U'm', "..... ..... ##.#. #.#.# #.#.# #.#.# #.#.#"},
    {U'n', "..... ..... #.##. ##..# #...# #...# #...#"},
    {U'o', "..... ..... .###. #...# #...# #...# .###."},
    {U'p', "..... ..... ####. #...# #...# #...# ####. #.... #...."},
    {U'q', "..... ..... .#### #...# #...# #...# .#### ....# ....#"},
    {U'r', ".... .... #.## ##.. #... #... #..."},
    {U's', "..... ..... .#### #.... .###. ....# ####."},
    {U't', ".#.. .#.. ###. .#.. .#.. .#.# ..#."},
    {U'u', "..... ..... #...# #...# #...# #..## .##.#"},
    {U'v', "..... ..... #...# #...# #...# .#.#. ..#.."},
    {U'w', "..... ..... #...# #...# #.#.# #.#.# .#.#."},
    {U'x', "..... ..... #...# .#.#. ..#.. .#.#. #...#"},
    {U'y', "..... ..... #...# #...# #...# #...# .#### ....# .###."},
    {U'z', "..... ..... ##### ...#. ..#.. .#... #####"},
    {U'{', "..# .#. .#. #.. .#. .#. ..#"},
    {U'|', "# # # # # # # # #"},
    {U'}', "#.. .#. .#. ..# .#. .#. #.."},
    {U'~', "..... ..... .#... #.#.# ...#. ..... ....."},
    {U'\u00b0', ".#. #.# .#. ... ... ... ..."},                                     // degree sign
    {U'\u00b5', "..... ..... #...# #...# #...# #..## ###.# #.... #...."},          // micro sign
};

// A parsed glyph: `width` cells wide, lit[row] has bit c set for a lit cell.
struct Glyph {
  char32_t code = 0;
  int width = 0;
  std::array<std::uint8_t, 9> lit{};
  bool on(int c, int r) const { return c >= 0 && c < width && r >= 0 && r < 9 && (lit[std::size_t(r)] >> c & 1u); }
};

const std::vector<Glyph>& glyphs() {
  static const std::vector<Glyph> table = [] {
    std::vector<Glyph> out;
    for (const GlyphText& g : kGlyphs) {
      Glyph parsed;
      parsed.code = g.code;
      int row = 0, col = 0;
      for (const char* p = g.rows;; ++p) {
        if (*p == ' ' || *p == '\0') {
          parsed.width = col, col = 0, ++row;
          if (*p == '\0') break;
          continue;
        }
        if (*p == '#') parsed.lit[std::size_t(row)] |= std::uint8_t(1u << col);
        ++col;
      }
      out.push_back(parsed);
    }
    return out;
  }();
  return table;
}

const Glyph& glyph_of(char32_t code) {
  static const Glyph* question = nullptr;
  for (const Glyph& g : glyphs()) {
    if (g.code == code) return g;
    if (g.code == U'?') question = &g;
  }
  return *question;
}

// The next code point of `s` from `at` (advanced); a byte that does not start
// a well-formed two-byte sequence (all the font needs beyond ASCII) is 0xFFFD.
char32_t next_code(std::string_view s, std::size_t& at) {
  const auto b = static_cast<unsigned char>(s[at++]);
  if (b < 0x80) return b;
  if ((b & 0xe0) == 0xc0 && at < s.size() && (static_cast<unsigned char>(s[at]) & 0xc0) == 0x80)
    return char32_t((b & 0x1fu) << 6 | (static_cast<unsigned char>(s[at++]) & 0x3fu));
  while (at < s.size() && (static_cast<unsigned char>(s[at]) & 0xc0) == 0x80) ++at;  // rest of a longer sequence
  return 0xfffd;
}

}  // namespace

double text_width(std::string_view utf8, double scale) {
  double cells = 0;
  for (std::size_t at = 0; at < utf8.size();) cells += glyph_of(next_code(utf8, at)).width + 1;
  return cells > 0 ? (cells - 1) * scale : 0.0;
}

double draw_text(Canvas& canvas, double x, double baseline_y, std::string_view utf8, double scale, unsigned rgb) {
  const double top = baseline_y - kFontCapCells * scale, start = x;
  canvas.begin_layer();
  for (std::size_t at = 0; at < utf8.size();) {
    const Glyph& g = glyph_of(next_code(utf8, at));
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < g.width; ++c) {
        if (!g.on(c, r)) continue;
        const double x0 = x + c * scale, y0 = top + r * scale;
        canvas.fill_rect(x0, y0, x0 + scale, y0 + scale, rgb);
        // Diagonal neighbours down-left and down-right, joined when their
        // shared sides are dark (a slope, not a corner of a filled block).
        for (int dc : {-1, 1})
          if (g.on(c + dc, r + 1) && !g.on(c + dc, r) && !g.on(c, r + 1))
            canvas.line(x0 + 0.5 * scale, y0 + 0.5 * scale, x0 + (dc + 0.5) * scale, y0 + 1.5 * scale, 0.75 * scale,
                        rgb);
      }
    x += (g.width + 1) * scale;
  }
  canvas.end_layer(rgb);
  return start + text_width(utf8, scale);
}

}  // namespace telenano::edge
