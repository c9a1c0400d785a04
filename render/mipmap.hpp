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

// The conservative maximum pyramid the terrain's ray march tests crossings
// against (shaders/terrain.frag): level 0 holds, for each cell of the map,
// the largest of its four corner heights ((xres-1) x (yres-1) texels); each
// further level halves the one below (floor, as GL's mip chain), a texel
// taking the largest of its 2x2 texels below and, in the last row or column
// of an odd-sized level, the third one too. So texel (i, j) of level L bounds
// every cell in [i·2^L, (i+1)·2^L) x [j·2^L, (j+1)·2^L) (the last texel of a
// row or column: every cell to the edge), and so every point of the mesh
// over them. Returned level by level.
std::vector<std::vector<float>> max_pyramid(const std::vector<float>& heights, int xres, int yres);

// glTexImage2D of max_pyramid's levels 1, 2, ... (2x2 cells and up) into the
// bound GL_TEXTURE_2D's levels 0, 1, ... as GL_R16F (the march reads a
// cell's bound from its four corners), each value raised by one 16-bit step
// first (2^-10 of ẑ ∈ [0,1]) so that rounding to 16 bits cannot bring a
// bound below its heights. Returns the number of pyramid levels (level 0,
// the cells, included).
int upload_max_pyramid(const std::vector<float>& heights, int xres, int yres);

}  // namespace telenano::render
