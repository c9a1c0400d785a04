#include "app/vision/blur_bin.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "physics/core/error.hpp"

namespace telenano::vision {

namespace {

// Reflect-101 (OpenCV's default border): -1 -> 1, n -> n - 2.
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

// out[0, n) += k * in[0, n); the two never overlap.
void multiply_add(float k, const float* __restrict in, float* __restrict out, int n) {
  for (int x = 0; x < n; ++x) out[x] += k * in[x];
}

}  // namespace

cv::Mat blur_and_bin(const cv::Mat& fine, double sigma_px, int factor) {
  if (fine.type() != CV_32FC3) throw InputError("blur_and_bin: a CV_32FC3 image");
  return blur_and_bin(fine.cols, fine.rows, [&](int r, float*) { return fine.ptr<float>(r); }, sigma_px, factor);
}

cv::Mat blur_and_bin(int w, int h, const FineRowSource& row, double sigma_px, int factor) {
  if (w < 1 || h < 1 || factor < 1 || factor > 8 || w % factor || h % factor || !(sigma_px > 0))
    throw InputError("blur_and_bin: an image whose size is a multiple of the factor (1-8), sigma > 0");
  const int W = w / factor, H = h / factor;
  // cv::GaussianBlur's kernel for a float image: 4 sigma each side.
  const int ksize = cvRound(sigma_px * 4 * 2 + 1) | 1, R = ksize / 2;
  const cv::Mat g = cv::getGaussianKernel(ksize, sigma_px, CV_32F);
  // The blur and the block mean as one kernel on the fine grid:
  // K[t] = (1/factor) sum_a g[t - a], t = -R .. R + factor - 1.
  const int taps = ksize + factor - 1;
  std::vector<float> K(std::size_t(taps), 0.f);
  for (int a = 0; a < factor; ++a)
    for (int k = 0; k < ksize; ++k) K[std::size_t(k + a)] += g.at<float>(k) / float(factor);

  // The fine rows of the current window, each kept in slot (row mod taps):
  // the window of binned row I is `taps` consecutive rows (reflected ones
  // fall inside it), so no row is dropped while it is still needed.
  const std::size_t n = std::size_t(w) * 3;
  std::vector<float> rows(std::size_t(taps) * n);
  std::vector<const float*> held(std::size_t(taps), nullptr);
  std::vector<int> held_row(std::size_t(taps), -1);
  const auto fine_row = [&](int r) {
    const std::size_t slot = std::size_t(r % taps);
    if (held_row[slot] != r) {
      held[slot] = row(r, rows.data() + slot * n);
      held_row[slot] = r;
    }
    return held[slot];
  };

  cv::Mat binned(H, W, CV_32FC3);
  std::vector<float> mid(n);
  const int span = W + (taps + factor - 1) / factor;  // per phase
  std::vector<float> phase(std::size_t(3 * factor * span));
  std::vector<float> acc(static_cast<std::size_t>(W));
  for (int I = 0; I < H; ++I) {
    // Down the columns: sum_t K[t] fine row (factor I + t - R), each term a
    // contiguous multiply-add over the w x 3 values of a row.
    std::fill(mid.begin(), mid.end(), 0.f);
    for (int t = 0; t < taps; ++t)
      multiply_add(K[std::size_t(t)], fine_row(reflect101(factor * I + t - R, h)), mid.data(), int(n));

    // Along the row: padded (reflect-101) and split into `factor` phases per
    // channel, so that pixel factor J + t - R is phase (t mod factor) at
    // J + t / factor: contiguous in J again.
    const float* row_in = mid.data();
    for (int a = 0; a < factor; ++a)
      for (int m = 0; m < span; ++m) {
        const int x = reflect101(factor * m + a - R, w);
        for (int c = 0; c < 3; ++c) phase[std::size_t((c * factor + a) * span + m)] = row_in[3 * x + c];
      }
    float* out = binned.ptr<float>(I);
    for (int c = 0; c < 3; ++c) {
      std::fill(acc.begin(), acc.end(), 0.f);
      for (int t = 0; t < taps; ++t) {
        multiply_add(K[std::size_t(t)], phase.data() + std::size_t((c * factor + t % factor) * span + t / factor),
                     acc.data(), W);
      }
      for (int J = 0; J < W; ++J) out[3 * J + c] = acc[std::size_t(J)];
    }
  }
  return binned;
}

}  // namespace telenano::vision
