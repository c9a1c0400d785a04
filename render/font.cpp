#include "render/font.hpp"

#include <stb_truetype.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "render/mipmap.hpp"

namespace telenano::render {

std::string default_font_path() {
  const char* env = std::getenv("TELENANO_FONT");
  if (env && *env) return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

std::vector<unsigned> decode_latin1(const std::string& s) {
  std::vector<unsigned> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      out.push_back(c);
    } else if ((c & 0xE0) == 0xC0 && i + 1 < s.size()) {
      const unsigned cp = ((c & 0x1Fu) << 6) | (static_cast<unsigned char>(s[i + 1]) & 0x3Fu);
      out.push_back(cp <= 0xFF ? cp : '?');
      ++i;
    } else {
      // Longer sequences: skip their continuation bytes.
      while (i + 1 < s.size() && (static_cast<unsigned char>(s[i + 1]) & 0xC0) == 0x80) ++i;
      out.push_back('?');
    }
  }
  return out;
}

Font::Font(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read font " + path);
  const std::vector<unsigned char> ttf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  stbtt_fontinfo info;
  if (ttf.empty() || !stbtt_InitFont(&info, ttf.data(), stbtt_GetFontOffsetForIndex(ttf.data(), 0)))
    throw std::runtime_error("not a TrueType font: " + path);
  int asc = 0, desc = 0, gap = 0;
  stbtt_GetFontVMetrics(&info, &asc, &desc, &gap);
  ascent_ = float(asc) * stbtt_ScaleForPixelHeight(&info, kBakePx);

  constexpr int kAtlas = 512;
  std::vector<unsigned char> bitmap(kAtlas * kAtlas);
  std::vector<stbtt_bakedchar> baked(kCount);
  if (stbtt_BakeFontBitmap(ttf.data(), 0, kBakePx, bitmap.data(), kAtlas, kAtlas, kFirst, kCount, baked.data()) <= 0)
    throw std::runtime_error("font atlas too small for " + path);
  for (int i = 0; i < kCount; ++i) {
    const stbtt_bakedchar& b = baked[std::size_t(i)];
    glyphs_[std::size_t(i)] = {b.xoff,
                               b.yoff,
                               b.xoff + float(b.x1 - b.x0),
                               b.yoff + float(b.y1 - b.y0),
                               float(b.x0) / kAtlas,
                               float(b.y0) / kAtlas,
                               float(b.x1) / kAtlas,
                               float(b.y1) / kAtlas,
                               b.xadvance};
  }
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  upload_mipmapped(GL_R8, GL_RED, bitmap, kAtlas, kAtlas, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check_gl("Font");
}

Font::~Font() { glDeleteTextures(1, &texture_); }

const Font::Glyph* Font::glyph(unsigned cp) const {
  if (cp < unsigned(kFirst) || cp >= unsigned(kFirst + kCount)) cp = '?';
  return &glyphs_[cp - unsigned(kFirst)];
}

float Font::width(const std::string& utf8, float size_px) const {
  float w = 0;
  for (unsigned cp : decode_latin1(utf8)) w += glyph(cp)->advance;
  return w * size_px / kBakePx;
}

}  // namespace telenano::render
