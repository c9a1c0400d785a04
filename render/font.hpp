// Text for labels: a TrueType font (DejaVu Sans from Debian's
// fonts-dejavu-core by default) baked once with stb_truetype into a
// mipmapped alpha atlas holding Latin-1 (so "µm" and "°" work).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "physics/core/no_copy.hpp"
#include "render/gl.hpp"

namespace telenano::render {

// Where Debian puts DejaVu Sans; $TELENANO_FONT overrides it.
std::string default_font_path();

class Font : core::NoCopy {
 public:
  // Throws std::runtime_error when the file cannot be read or baked.
  explicit Font(const std::string& ttf_path);
  ~Font();

  struct Glyph {
    float x0, y0, x1, y1;  // quad relative to the pen, at bake size (y down)
    float u0, v0, u1, v1;  // atlas coordinates
    float advance;
  };
  static constexpr float kBakePx = 32.f;
  static constexpr int kFirst = 32, kCount = 224;  // U+0020..U+00FF
  GLuint texture() const { return texture_; }
  const Glyph* glyph(unsigned code_point) const;
  // Width of `utf8` at `size_px`.
  float width(const std::string& utf8, float size_px) const;
  // Ascent above the baseline at `size_px`.
  float ascent(float size_px) const { return ascent_ * size_px / kBakePx; }

 private:
  GLuint texture_ = 0;
  std::array<Glyph, kCount> glyphs_{};
  float ascent_ = 0;
};

// Latin-1 code points of a UTF-8 string (others become '?').
std::vector<unsigned> decode_latin1(const std::string& utf8);

}  // namespace telenano::render
