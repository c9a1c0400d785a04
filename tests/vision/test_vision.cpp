// The OM panel's vision (app/vision_*.hpp): particle detectors against the
// true centres of the synthetic view, the simulated camera's frame, and the
// frame sources.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/vision/accuracy.hpp"
#include "app/vision/detect.hpp"
#include "app/vision/frame_source.hpp"
#include "app/vision/om_camera.hpp"
#include "physics/core/error.hpp"

using namespace telenano;

using Eigen::Vector2d;

namespace {

const vision::DetectorAccuracy& row(const std::vector<vision::DetectorAccuracy>& rows, const std::string& method,
                                const std::string& condition, double radius) {
  for (const auto& r : rows)
    if (r.method == method && r.condition == condition && r.radius_m == radius) return r;
  throw std::runtime_error("no row " + method + " " + condition);
}

}  // namespace

TEST(Detectors, ErrorsAgainstTheTrueCentreOnTheSyntheticView) {
  // 12 particles per case at random sub-pixel places, clicked within half a
  // radius of their centre (bench detect runs 40 and prints the table).
  const auto rows = vision::measure_detector_accuracy(12, 5, 0.5);
  for (double r : {1e-6, 0.5e-6}) {
    for (const char* m : {"components", "ellipse"}) {
      // Without noise the robust detectors are sub-pixel to better than
      // 0.1 px (measured ~0.04 px at worst: the camera warp and the
      // vignetting gradient across the particle).
      EXPECT_EQ(row(rows, m, "clean", r).found, 12);
      EXPECT_LT(row(rows, m, "clean", r).max_error_px, 0.1) << m << " " << r;
      // The synthetic view's own camera noise (1.5/255) changes little.
      EXPECT_LT(row(rows, m, "camera", r).max_error_px, 0.1) << m << " " << r;
      // Four times the noise and a 0.9 um PSF: still a fraction of a pixel.
      EXPECT_LT(row(rows, m, "noisy-blurred", r).max_error_px, 0.6) << m << " " << r;
    }
    // The thesis' threshold centroid: fine on clean images, but worse than
    // the components detector in every condition.
    for (const char* c : {"clean", "camera", "noisy-blurred"}) {
      EXPECT_EQ(row(rows, "threshold", c, r).found, 12);
      EXPECT_LT(row(rows, "threshold", c, r).max_error_px, 0.8);
      EXPECT_GT(row(rows, "threshold", c, r).rms_error_px, row(rows, "components", c, r).rms_error_px) << c;
    }
  }
}

TEST(Detectors, TheThesisWindowClippedByAnOffCentreClickBiasesTheCentroid) {
  // A click at the particle's edge: the thesis' window (2.5 r around the
  // click) cuts part of the particle away; the robust detector re-centres.
  vision::OmCamera cam = vision::thesis_camera();
  cam.cantilever = false;
  cam.noise = 0;
  const Vector2d truth(321.37, 240.81);
  const Vector2d q = cam.sample_of(truth, Vector2d::Zero());
  telenano::core::ParticleState p;
  p.center_m = Eigen::Vector3d(q.x(), q.y(), 1e-6);
  p.radius_m = 1e-6;
  const telenano::core::Image img = vision::render_om_frame(cam, Vector2d::Zero(), {p});
  vision::DetectOptions o;
  o.expected_radius_px = 1e-6 / 95e-9;
  o.window_px = 12;  // tight: the thesis' L about one particle diameter
  const Vector2d click = truth + Vector2d(9.0, 0.0);
  o.method = vision::DetectMethod::threshold;
  const vision::Detection t = vision::detect_particle(img, click, o);
  o.method = vision::DetectMethod::components;
  const vision::Detection c = vision::detect_particle(img, click, o);
  ASSERT_TRUE(t.found);
  ASSERT_TRUE(c.found);
  EXPECT_GT((t.center_px - truth).norm(), 1.0);
  EXPECT_LT((c.center_px - truth).norm(), 0.1);
}

TEST(Detectors, BadClicksAndEmptyImagesAreReportedNotThrown) {
  telenano::core::Image empty;
  EXPECT_FALSE(vision::detect_particle(empty, Vector2d(1, 1)).found);
  telenano::core::Image flat(64, 48, 3);
  std::fill(flat.pixels.begin(), flat.pixels.end(), 200);
  const vision::Detection outside = vision::detect_particle(flat, Vector2d(-3, 10));
  EXPECT_FALSE(outside.found);
  EXPECT_FALSE(outside.why.empty());
  const vision::Detection nothing = vision::detect_particle(flat, Vector2d(30, 20));
  EXPECT_FALSE(nothing.found);
  EXPECT_NE(nothing.why.find("contrast"), std::string::npos) << nothing.why;
  EXPECT_EQ(vision::parse_detect_method("ellipse"), vision::DetectMethod::ellipse);
  EXPECT_FALSE(vision::parse_detect_method("blob").has_value());
}

TEST(Detectors, BrightParticlesWithThePrintedPolarity) {
  // The thesis' test "three channels above T_p" on a bright disc.
  telenano::core::Image img(80, 80, 3);
  std::fill(img.pixels.begin(), img.pixels.end(), 60);
  const Vector2d centre(40.3, 37.6);
  for (int r = 0; r < 80; ++r)
    for (int c = 0; c < 80; ++c)
      if ((Vector2d(c + 0.5, r + 0.5) - centre).norm() < 8) std::fill_n(img.at(c, r), 3, 230);
  vision::DetectOptions o;
  o.method = vision::DetectMethod::threshold;
  o.polarity = vision::Polarity::bright;
  o.threshold = 150;
  o.window_px = 20;
  const vision::Detection d = vision::detect_particle(img, Vector2d(42, 36), o);
  ASSERT_TRUE(d.found);
  // A hard-edged disc of ~200 pixels: its pixel centroid is within ~0.1 px.
  EXPECT_LT((d.center_px - centre).norm(), 0.15);
  EXPECT_NEAR(d.radius_px, 8.0, 0.3);
}

TEST(OmCamera, FrameMapsTheTipAndRegionsAgreeWithTheWholeFrame) {
  vision::OmCamera cam = vision::thesis_camera(3.0, 4.0, Vector2d(300, 80));
  EXPECT_LT((cam.tip_pixel() - Vector2d(300, 80)).norm(), 1e-9);
  const Vector2d tip(12e-6, -2e-6), q(15e-6, 9e-6);
  EXPECT_LT((cam.sample_of(cam.pixel_of(q, tip), tip) - q).norm(), 1e-15);
  // The mirrored camera: sample +x goes to image -x (phi small).
  EXPECT_LT(cam.pixel_of(tip + Vector2d(1e-6, 0), tip).x(), cam.tip_pixel().x());
  cam.cantilever = false;
  cam.noise = 0;
  telenano::core::ParticleState p;
  p.center_m = Eigen::Vector3d(q.x(), q.y(), 0.5e-6);
  p.radius_m = 0.5e-6;
  const Vector2d truth = cam.pixel_of(q, tip);
  const telenano::core::Image full = vision::render_om_frame(cam, tip, {p});
  const vision::Roi roi{int(truth.x()) - 30, int(truth.y()) - 30, 60, 60};
  const telenano::core::Image part = vision::render_om_frame(cam, tip, {p}, roi);
  ASSERT_EQ(part.width, 60);
  const vision::Detection a = vision::detect_particle(full, truth);
  const vision::Detection b = vision::detect_particle(part, truth - Vector2d(roi.x0, roi.y0));
  ASSERT_TRUE(a.found && b.found);
  EXPECT_LT((a.center_px - truth).norm(), 0.1);
  EXPECT_LT((b.center_px + Vector2d(roi.x0, roi.y0) - a.center_px).norm(), 0.05);
}

TEST(Detectors, DetectAllFindsEveryParticleOfTheSyntheticFrame) {
  // Seven particles (two sizes) on the thesis camera's frame, with its
  // cantilever silhouette and camera noise: every one found, none extra,
  // each centre within 0.1 px of the truth (the click detector's accuracy).
  const vision::OmCamera cam = vision::thesis_camera();
  const Vector2d tip(15e-6, 5e-6);
  const std::vector<Vector2d> px = {{80.3, 210.7},  {200.6, 300.2}, {330.1, 250.5}, {460.8, 380.4},
                                    {560.2, 200.9}, {150.5, 420.3}, {400.4, 150.6}};
  std::vector<telenano::core::ParticleState> ps;
  for (std::size_t i = 0; i < px.size(); ++i) {
    telenano::core::ParticleState p;
    p.radius_m = i % 2 ? 0.5e-6 : 1e-6;
    const Vector2d q = cam.sample_of(px[i], tip);
    p.center_m = Eigen::Vector3d(q.x(), q.y(), p.radius_m);
    ps.push_back(p);
  }
  const telenano::core::Image frame = vision::render_om_frame(cam, tip, ps, std::nullopt, 11);
  for (double expected_px : {0.0, 1e-6 / cam.frame.scale_m_per_px}) {
    vision::DetectOptions o;
    o.expected_radius_px = expected_px;
    const auto found = vision::detect_all(frame, o);
    // With the large ones' radius expected, the small (half of it) still
    // pass the 0.4 lower bound; the cantilever's silhouette is none.
    ASSERT_EQ(found.size(), px.size()) << "expected radius " << expected_px;
    for (const Vector2d& truth : px) {
      double best = 1e300;
      for (const auto& d : found) best = std::min(best, (d.center_px - truth).norm());
      EXPECT_LT(best, 0.1) << truth.transpose() << " expected radius " << expected_px;
    }
    for (std::size_t i = 1; i < found.size(); ++i) EXPECT_LE(found[i - 1].center_px.y(), found[i].center_px.y());
  }
  // A frame with nothing on it, and an empty one.
  EXPECT_TRUE(vision::detect_all(vision::render_om_frame(cam, tip, {}, std::nullopt, 12)).empty());
  EXPECT_TRUE(vision::detect_all(telenano::core::Image{}).empty());
}

TEST(FrameSources, VideoFileRoundTripAndBadSpecs) {
  const auto path = std::filesystem::temp_directory_path() / ("telenano-om-" + std::to_string(::getpid()) + ".avi");
  std::vector<telenano::core::Image> frames;
  for (int k = 0; k < 3; ++k) {
    telenano::core::Image f(64, 48, 3);
    for (int r = 0; r < 48; ++r)
      for (int c = 0; c < 64; ++c) {
        f.at(c, r)[0] = std::uint8_t(40 + 60 * k);  // red level tells the frame
        f.at(c, r)[1] = 100;
        f.at(c, r)[2] = 30;
      }
    frames.push_back(f);
  }
  vision::write_video(path.string(), frames, 5);
  auto src = vision::open_frame_source("file:" + path.string());
  telenano::core::Image got;
  for (int k = 0; k < 4; ++k) {  // the fourth read loops back to the first frame
    ASSERT_TRUE(src->read(got)) << k;
    ASSERT_EQ(got.width, 64);
    ASSERT_EQ(got.height, 48);
    // MJPG is lossy: a few grey levels; the channel order must be RGB.
    EXPECT_NEAR(got.at(32, 24)[0], 40 + 60 * (k % 3), 8) << k;
    EXPECT_NEAR(got.at(32, 24)[2], 30, 8);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(vision::open_frame_source("file:/nonexistent/om.avi"), telenano::FileError);
  EXPECT_THROW(vision::open_frame_source("camera:x"), telenano::InputError);
  EXPECT_THROW(vision::open_frame_source("synthetic"), telenano::InputError);
  EXPECT_THROW(vision::open_frame_source("webcam"), telenano::InputError);
  auto synth = vision::open_frame_source("synthetic", [] { return telenano::core::Image(8, 8, 3); });
  EXPECT_TRUE(synth->read(got));
  EXPECT_EQ(got.width, 8);
}
