// A Gaussian blur followed by binning, in one pass: what cv::GaussianBlur
// (OpenCV's kernel for float images, reflect-101 border) then cv::resize
// with INTER_AREA by a whole factor give, computed only where the binned
// image needs it. The synthetic OM image (om_synthetic.cpp) is made on a
// grid 3x finer than the camera's, blurred by the diffraction-limited PSF
// (σ ≈ 7 fine pixels) and averaged down: blurring every fine pixel first
// did ~9x the needed work (docs/visulator.md, snapshot).
#pragma once

#include <functional>
#include <opencv2/core.hpp>

namespace telenano::vision {

// `fine`: CV_32FC3, its size a multiple of `factor` (1-8) both ways.
// Returns CV_32FC3 of size fine / factor: pixel (I, J) is the mean over the
// factor x factor block at (factor I, factor J) of `fine` blurred by a
// Gaussian of `sigma_px` fine pixels.
cv::Mat blur_and_bin(const cv::Mat& fine, double sigma_px, int factor);

// The same for a fine image that is never held whole: `row(r, scratch)`
// gives fine row r (0 <= r < h) as w x 3 floats, written to `scratch` (room
// for them) or held elsewhere; its pointer stays valid until the next call.
// Each row is asked for about once, in increasing order but for the
// reflected rows at the edges; ~1.3 MB of rows are kept (the blur's window).
using FineRowSource = std::function<const float*(int r, float* scratch)>;
cv::Mat blur_and_bin(int w, int h, const FineRowSource& row, double sigma_px, int factor);

}  // namespace telenano::vision
