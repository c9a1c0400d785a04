#include "physics/core/mesh_data.hpp"

#include <algorithm>

namespace telenano::core {

void MeshData::bounds(float lo[3], float hi[3]) const {
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = 0.f;
  for (std::size_t i = 0; i + 2 < positions.size(); i += 3)
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = i == 0 ? positions[i + k] : std::min(lo[k], positions[i + k]);
      hi[k] = i == 0 ? positions[i + k] : std::max(hi[k], positions[i + k]);
    }
}

}  // namespace telenano::core
