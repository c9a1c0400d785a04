#include "physics/numerics/matrix_exponential.hpp"

#include <Eigen/LU>
#include <cmath>

namespace telenano::physics {

Eigen::Matrix4d matrix_exponential(const Eigen::Matrix4d& a) {
  // Scale so that ‖A/2^s‖₁ ≤ 0.5: the [6/6] Padé error there is below
  // 1e-17 (Golub & Van Loan, Alg. 11.3.1), then square s times.
  const double norm = a.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = std::max(0, static_cast<int>(std::ceil(std::log2(norm / 0.5))));
  const Eigen::Matrix4d x = a / std::ldexp(1.0, squarings);

  // Padé [6/6]: N(x) = Σ c_k x^k, D(x) = Σ (-1)^k c_k x^k,
  // c_k = (12-k)! 6! / (12! k! (6-k)!).
  constexpr double c[7] = {1.0, 0.5, 5.0 / 44.0, 1.0 / 66.0, 1.0 / 792.0, 1.0 / 15840.0, 1.0 / 665280.0};
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  const Eigen::Matrix4d x2 = x * x;
  const Eigen::Matrix4d x4 = x2 * x2;
  const Eigen::Matrix4d x6 = x4 * x2;
  const Eigen::Matrix4d even = c[0] * identity + c[2] * x2 + c[4] * x4 + c[6] * x6;
  const Eigen::Matrix4d odd = x * (c[1] * identity + c[3] * x2 + c[5] * x4);
  Eigen::Matrix4d result = (even - odd).partialPivLu().solve(even + odd);
  for (int i = 0; i < squarings; ++i) result = result * result;
  return result;
}

}  // namespace telenano::physics
