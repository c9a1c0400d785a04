// Mipmapped textures built on the CPU and uploaded level by level, instead of
// glGenerateMipmap: on llvmpipe that call JIT-compiles a blit shader for each
// texture format (tens of ms each, and Mesa's shader cache does not keep
// them), which was the largest share of a small snapshot's set-up.
//
// Each level halves the one above (floor, at least 1) and samples it
// bilinearly at its own texel centres, clamped to the edge, as Mesa's
// blit-based generator does: a 2x2 box average where a size is even.
#pragma once

#include <cstdint>
#include <vector>

#include "render/gl.hpp"

namespace telenano::render {

// The next level of `src` (w x h texels of `channels` values, row-major).
std::vector<float> half_level(const std::vector<float>& src, int w, int h, int channels);
std::vector<std::uint8_t> half_level(const std::vector<std::uint8_t>& src, int w, int h, int channels);

// glTexImage2D of every level into the bound GL_TEXTURE_2D: level 0 from
// `texels`, the others from half_level. `format` has `channels` components
// (GL_RED 1, GL_RG 2, GL_RGB 3, GL_RGBA 4); 8-bit rows are uploaded with an
// unpack alignment of 1.
void upload_mipmapped(GLint internal_format, GLenum format, const std::vector<float>& texels, int w, int h,
                      int channels);
void upload_mipmapped(GLint internal_format, GLenum format, const std::vector<std::uint8_t>& texels, int w, int h,
                      int channels);

}  // namespace telenano::render
