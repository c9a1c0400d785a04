#include "physics/core/height_map.hpp"

#include <cmath>

#include "physics/core/error.hpp"

namespace telenano::core {

HeightMap::HeightMap(int xres_, int yres_, double xreal, double yreal)
    : xres(xres_), yres(yres_), xreal_m(xreal), yreal_m(yreal) {
  if (xres_ <= 0 || yres_ <= 0) throw InputError("height map: resolution must be positive");
  if (std::size_t(xres_) * std::size_t(yres_) > kMaxSamples)
    throw InputError("height map: more than 2^28 samples");
  data.assign(std::size_t(xres_) * std::size_t(yres_), 0.0);
}

void HeightMap::validate() const {
  validate_header();
  if (data.size() != std::size_t(xres) * std::size_t(yres))
    throw InputError("height map '" + title + "': data size does not match xres*yres");
}

void HeightMap::validate_header() const {
  if (xres <= 0 || yres <= 0)
    throw InputError("height map '" + title + "': resolution " + std::to_string(xres) + "x" + std::to_string(yres) +
                     " is not positive");
  if (std::size_t(xres) * std::size_t(yres) > kMaxSamples)
    throw InputError("height map '" + title + "': more than 2^28 samples");
  if (!(std::isfinite(xreal_m) && xreal_m > 0 && std::isfinite(yreal_m) && yreal_m > 0))
    throw InputError("height map '" + title + "': physical size must be positive and finite");
  if (!(std::isfinite(xoff_m) && std::isfinite(yoff_m)))
    throw InputError("height map '" + title + "': offsets must be finite");
}

}  // namespace telenano::core
