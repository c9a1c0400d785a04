#include "render/mipmap.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace telenano::render {

namespace {

// Source texel pair and weight of the next level's texel centre `i` along
// one axis (n source texels, m destination texels), clamped to the edge.
struct Tap {
  int a, b;
  float t;
};

std::vector<Tap> taps(int n, int m) {
  std::vector<Tap> out(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const double s = (i + 0.5) * double(n) / double(m) - 0.5;
    const int a = int(std::floor(s));
    out[std::size_t(i)] = {std::clamp(a, 0, n - 1), std::clamp(a + 1, 0, n - 1), float(s - a)};
  }
  return out;
}

template <class T>
std::vector<T> half(const std::vector<T>& src, int w, int h, int ch) {
  const int w2 = std::max(w / 2, 1), h2 = std::max(h / 2, 1);
  const std::vector<Tap> tx = taps(w, w2), ty = taps(h, h2);
  std::vector<T> out(std::size_t(w2) * std::size_t(h2) * std::size_t(ch));
  const auto at = [&](int c, int r, int k) {
    return float(src[(std::size_t(r) * std::size_t(w) + std::size_t(c)) * std::size_t(ch) + std::size_t(k)]);
  };
  for (int r = 0; r < h2; ++r) {
    const Tap y = ty[std::size_t(r)];
    for (int c = 0; c < w2; ++c) {
      const Tap x = tx[std::size_t(c)];
      for (int k = 0; k < ch; ++k) {
        const float top = at(x.a, y.a, k) + x.t * (at(x.b, y.a, k) - at(x.a, y.a, k));
        const float bottom = at(x.a, y.b, k) + x.t * (at(x.b, y.b, k) - at(x.a, y.b, k));
        const float v = top + y.t * (bottom - top);
        T& o = out[(std::size_t(r) * std::size_t(w2) + std::size_t(c)) * std::size_t(ch) + std::size_t(k)];
        if constexpr (std::is_same_v<T, std::uint8_t>)
          o = std::uint8_t(std::clamp(std::lround(v), 0L, 255L));
        else
          o = v;
      }
    }
  }
  return out;
}

template <class T>
void upload(GLint internal_format, GLenum format, GLenum type, const std::vector<T>& texels, int w, int h, int ch) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, sizeof(T) == 1 ? 1 : 4);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, w, h, 0, format, type, texels.data());
  std::vector<T> level;
  const std::vector<T>* above = &texels;
  for (int k = 1; w > 1 || h > 1; ++k) {
    level = half(*above, w, h, ch);
    w = std::max(w / 2, 1), h = std::max(h / 2, 1);
    glTexImage2D(GL_TEXTURE_2D, k, internal_format, w, h, 0, format, type, level.data());
    above = &level;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

// The next level of a maximum pyramid: texel i takes texels 2i and 2i+1
// (and 2i+2 for the last of an odd-sized level) along each axis.
std::vector<float> half_max(const std::vector<float>& src, int w, int h) {
  const int w2 = std::max(w / 2, 1), h2 = std::max(h / 2, 1);
  const auto span = [](int i, int n, int m) {  // source range [a, b) of destination texel i
    const int a = std::min(2 * i, n - 1);
    return std::pair{a, i == m - 1 ? n : std::min(2 * i + 2, n)};
  };
  std::vector<float> out(std::size_t(w2) * std::size_t(h2));
  for (int r = 0; r < h2; ++r) {
    const auto [r0, r1] = span(r, h, h2);
    for (int c = 0; c < w2; ++c) {
      const auto [c0, c1] = span(c, w, w2);
      float m = src[std::size_t(r0) * std::size_t(w) + std::size_t(c0)];
      for (int rr = r0; rr < r1; ++rr)
        for (int cc = c0; cc < c1; ++cc) m = std::max(m, src[std::size_t(rr) * std::size_t(w) + std::size_t(cc)]);
      out[std::size_t(r) * std::size_t(w2) + std::size_t(c)] = m;
    }
  }
  return out;
}

}  // namespace

std::vector<std::vector<float>> max_pyramid(const std::vector<float>& heights, int xres, int yres) {
  int w = std::max(xres - 1, 1), h = std::max(yres - 1, 1);
  std::vector<std::vector<float>> levels(1);
  std::vector<float>& cells = levels[0];
  cells.resize(std::size_t(w) * std::size_t(h));
  const auto z = [&](int c, int r) {
    return heights[std::size_t(std::min(r, yres - 1)) * std::size_t(xres) + std::size_t(std::min(c, xres - 1))];
  };
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      cells[std::size_t(r) * std::size_t(w) + std::size_t(c)] =
          std::max(std::max(z(c, r), z(c + 1, r)), std::max(z(c, r + 1), z(c + 1, r + 1)));
  while (w > 1 || h > 1) {
    levels.push_back(half_max(levels.back(), w, h));
    w = std::max(w / 2, 1), h = std::max(h / 2, 1);
  }
  return levels;
}

int upload_max_pyramid(const std::vector<float>& heights, int xres, int yres) {
  std::vector<std::vector<float>> levels = max_pyramid(heights, xres, yres);
  int w = std::max(xres - 1, 1), h = std::max(yres - 1, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (std::size_t k = 1; k < levels.size(); ++k) {
    w = std::max(w / 2, 1), h = std::max(h / 2, 1);
    for (float& v : levels[k]) v += 1.f / 1024.f;
    glTexImage2D(GL_TEXTURE_2D, GLint(k - 1), GL_R16F, w, h, 0, GL_RED, GL_FLOAT, levels[k].data());
  }
  return int(levels.size());
}

std::vector<float> half_level(const std::vector<float>& src, int w, int h, int channels) {
  return half(src, w, h, channels);
}

std::vector<std::uint8_t> half_level(const std::vector<std::uint8_t>& src, int w, int h, int channels) {
  return half(src, w, h, channels);
}

void upload_mipmapped(GLint internal_format, GLenum format, const std::vector<float>& texels, int w, int h,
                      int channels) {
  upload(internal_format, format, GL_FLOAT, texels, w, h, channels);
}

void upload_mipmapped(GLint internal_format, GLenum format, const std::vector<std::uint8_t>& texels, int w, int h,
                      int channels) {
  upload(internal_format, format, GL_UNSIGNED_BYTE, texels, w, h, channels);
}

}  // namespace telenano::render
