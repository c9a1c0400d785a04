// blur_and_bin (app/vision/blur_bin.hpp): the synthetic OM image's PSF blur
// and binning to camera pixels in one pass must give what OpenCV's
// GaussianBlur then an INTER_AREA resize give (the two steps it replaced).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <vector>

#include "app/vision/blur_bin.hpp"
#include "physics/core/error.hpp"

using namespace telenano;

namespace {

cv::Mat random_image(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
  // A sharp bright disc as well: the edges a particle makes.
  cv::circle(m, {w / 3, h / 2}, std::max(2, h / 5), cv::Scalar(0.95, 0.74, 0.33), cv::FILLED);
  return m;
}

}  // namespace

// Images larger and smaller than the kernel (the border reflected several
// times), factors 1-3, the PSF's σ and a narrow one. Tolerance 2e-5 on
// values in [0, 1]: float sums of up to ~60 products summed in another
// order than OpenCV's (each ~6e-8 relative).
TEST(BlurAndBin, MatchesGaussianBlurThenAreaResize) {
  struct Case {
    int w, h, factor;
    double sigma;
  };
  for (const Case c : {Case{96, 72, 3, 6.7}, Case{60, 45, 3, 2.1}, Case{40, 30, 2, 3.0}, Case{33, 21, 1, 4.0},
                       Case{12, 9, 3, 6.7}}) {
    const cv::Mat fine = random_image(c.w, c.h, unsigned(c.w * 7 + c.factor));
    cv::Mat blurred, expected;
    cv::GaussianBlur(fine, blurred, cv::Size(0, 0), c.sigma);
    cv::resize(blurred, expected, cv::Size(c.w / c.factor, c.h / c.factor), 0, 0, cv::INTER_AREA);
    const cv::Mat got = vision::blur_and_bin(fine, c.sigma, c.factor);
    ASSERT_EQ(got.size(), expected.size());
    ASSERT_EQ(got.type(), CV_32FC3);
    EXPECT_LT(cv::norm(got, expected, cv::NORM_INF), 2e-5) << c.w << "x" << c.h << " /" << c.factor << " sigma " << c.sigma;
  }
}

// The row source: the same result as the whole image, each row asked for
// about once (the reflected rows at the two edges again at most), so the
// OM image's rows are made once each.
TEST(BlurAndBin, RowsFromASourceAreAskedForAboutOnce) {
  const int w = 90, h = 120, factor = 3;
  const cv::Mat fine = random_image(w, h, 5);
  std::vector<int> asked(h, 0);
  const cv::Mat got = vision::blur_and_bin(
      w, h,
      [&](int r, float* scratch) {
        ++asked.at(std::size_t(r));
        std::copy(fine.ptr<float>(r), fine.ptr<float>(r) + 3 * w, scratch);
        return static_cast<const float*>(scratch);
      },
      6.7, factor);
  EXPECT_EQ(cv::norm(got, vision::blur_and_bin(fine, 6.7, factor), cv::NORM_INF), 0.0);
  for (int r = 0; r < h; ++r) EXPECT_EQ(asked[std::size_t(r)], 1) << "row " << r;
}

TEST(BlurAndBin, RefusesSizesThatAreNotAMultipleOfTheFactor) {
  EXPECT_THROW(vision::blur_and_bin(cv::Mat(10, 10, CV_32FC3, cv::Scalar(0)), 2.0, 3), InputError);
  EXPECT_THROW(vision::blur_and_bin(cv::Mat(9, 9, CV_32F, cv::Scalar(0)), 2.0, 3), InputError);
}
