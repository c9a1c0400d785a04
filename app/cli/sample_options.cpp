#include "app/cli/sample_options.hpp"

#include <cmath>
#include <sstream>

#include "physics/core/error.hpp"
#include "physics/core/height_map_ops.hpp"
#include "physics/core/json_fields.hpp"

namespace telenano::app {

namespace {

// Bounds of the options (SI units).
constexpr double kMinSize_m = 1e-10, kMaxSize_m = 1e-3;
constexpr long long kMaxPixelsPerSide = 8192;
constexpr double kMaxSamples = 16777216;  // 4096², keeps a scan well under a second or two
constexpr double kMinTipRadius_m = 1e-11, kMaxTipRadius_m = 1e-5;
constexpr double kMinHalfAngle_deg = 1, kMaxHalfAngle_deg = 60;
constexpr double kMaxTilt_deg = 20;  // below 90° − 60°: the cone's side stays steeper than the sample
constexpr double kMinRadius_m = 1e-9, kMaxRadius_m = 1e-4;

bool takes_particles(physics::SampleKind k) {
  return k == physics::SampleKind::particles || k == physics::SampleKind::qdots;
}

// "x,y,r;x,y,r;..." (metres); a trailing ';' is allowed.
std::vector<physics::Placement> parse_placements(const Args& args) {
  const std::string text = args.str("--particles-m");
  std::vector<physics::Placement> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ';')) {
    if (item.empty() && items.eof()) break;
    std::vector<double> v;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ',')) {
      auto x = parse_double(field);
      if (!x) args.fail("--particles-m: '" + field + "' in '" + item + "' is not a finite number");
      v.push_back(*x);
    }
    if (v.size() != 3) args.fail("--particles-m: '" + item + "' is not x,y,r (three numbers in metres)");
    if (!(v[2] >= kMinRadius_m && v[2] <= kMaxRadius_m))
      args.fail("--particles-m: radius " + field + " in '" + item + "' is outside [1e-09, 0.0001] m");
    out.push_back({v[0], v[1], v[2]});
  }
  if (out.empty()) args.fail("--particles-m: no particles in '" + text + "' (expected \"x,y,r;x,y,r;...\")");
  return out;
}

int pixel_count(const Args& args, double value) {
  if (value != std::floor(value)) args.fail("--pixels: " + json::format_number(value) + " is not an integer");
  return int(value);
}

// The particles and dots of the summary, in its key order (docs/samples.md).
const json::Fields<physics::Particle> kParticleFields = {TELENANO_JSON_MEMBERS(physics::Particle, x_m, y_m, z_m, radius_m)};
const json::Fields<physics::QuantumDot> kDotFields = {
    TELENANO_JSON_MEMBERS(physics::QuantumDot, x_m, y_m, base_radius_m, height_m)};

}  // namespace

// The shared options: name, value, help.
struct SampleOption {
  const char* name;
  const char* value;
  const char* help;
};
constexpr SampleOption kSampleOptions[] = {
    {"--size-m", "X[,Y]", "image size in metres (Y defaults to X); each kind has its own default"},
    {"--pixels", "N[,M]", "pixels per row and rows (M defaults to N)"},
    {"--mode", "true|contact|tapping",
     "true surface, contact-mode scan (tip dilation), or tapping (tip blunted by 1 nm); default contact"},
    {"--tip-radius-m", "R", "tip apex radius (default 30 nm; 10 nm for qdots, 0.2 nm for mica)"},
    {"--tip-half-angle-deg", "A", "conical tip of this half angle with a spherical apex (default: a sphere)"},
    {"--particles-m", "\"x,y,r;...\"",
     "particles (or dots) at these centres and radii, metres from the top-left corner, y down"},
    {"--count", "N", "this many particles (or dots) at random, non-overlapping places"},
    {"--radius-m", "R", "radius of the random particles (dots: base radius)"},
    {"--noise-m", "S", "Gaussian scan noise, standard deviation in metres (default 0)"},
    {"--tilt-deg", "X,Y", "sample tilt in degrees along x and y (default 0,0)"},
    {"--drift-m", "X,Y[,Z]", "piezo drift of the sample over the whole frame, metres (default 0,0,0)"},
    {"--line-offset-m", "S", "per-scan-line Gaussian offset, standard deviation in metres (default 0)"},
    {"--seed", "N", "seed of the random layout and noise (default 1)"},
};

void add_sample_options(Args& args) {
  for (const SampleOption& o : kSampleOptions) args.option(o.name, o.value, o.help);
}

std::vector<std::string> sample_option_names() {
  std::vector<std::string> names;
  for (const SampleOption& o : kSampleOptions) names.emplace_back(o.name);
  return names;
}

std::string sample_kind_help() { return physics::sample_kind_list() + " (digit:N for another digit than 4)"; }

SampleRequest sample_request(const std::string& kind_text, const Args& args) {
  using physics::SampleKind;
  // KIND, or digit:N.
  std::string name = kind_text;
  int digit = -1;
  if (name.rfind("digit:", 0) == 0) {
    const auto n = parse_integer(name.substr(6));
    if (!n || *n < 0 || *n > 9) args.fail("KIND '" + kind_text + "': the digit must be 0-9");
    digit = int(*n);
    name = "digit";
  }
  const auto kind = physics::parse_sample_kind(name);
  if (!kind) args.fail("KIND '" + kind_text + "' is not one of " + sample_kind_help());

  SampleRequest req;
  physics::SampleSpec& spec = req.spec;
  spec = physics::default_spec(*kind);
  if (digit >= 0) spec.digit = digit;

  if (args.has("--size-m")) {
    const auto size = args.numbers("--size-m", 1, 2, kMinSize_m, kMaxSize_m);
    spec.xreal_m = size[0];
    spec.yreal_m = size.size() > 1 ? size[1] : size[0];
  }
  if (args.has("--pixels")) {
    const auto px = args.numbers("--pixels", 1, 2, 2, double(kMaxPixelsPerSide));
    spec.xres = pixel_count(args, px[0]);
    spec.yres = px.size() > 1 ? pixel_count(args, px[1]) : spec.xres;
    if (double(spec.xres) * spec.yres > kMaxSamples)
      args.fail("--pixels: " + std::to_string(spec.xres) + "x" + std::to_string(spec.yres) +
                " is more than 4096x4096 samples");
  }

  // Particles and dots.
  for (const char* opt : {"--particles-m", "--count", "--radius-m"})
    if (args.has(opt) && !takes_particles(*kind))
      args.fail(std::string(opt) + " applies to the particles and qdots kinds, not " + name);
  if (args.has("--particles-m")) {
    if (args.has("--count") || args.has("--radius-m"))
      args.fail("--particles-m places the particles itself; leave out --count and --radius-m");
    spec.placements = parse_placements(args);
  }
  spec.count = int(args.integer("--count", spec.count, 1, 10000));
  if (args.has("--radius-m")) spec.radii_m = {args.number("--radius-m", 0, kMinRadius_m, kMaxRadius_m)};

  const auto tilt = args.numbers("--tilt-deg", 1, 2, -kMaxTilt_deg, kMaxTilt_deg);
  if (!tilt.empty()) {
    spec.tilt_x_deg = tilt[0];
    spec.tilt_y_deg = tilt.size() > 1 ? tilt[1] : 0.0;
  }
  spec.seed = std::uint64_t(args.integer("--seed", 1, 0, (1ll << 53)));

  // The scan.
  physics::ScanOptions& scan = req.scan;
  scan.mode = *physics::parse_scan_mode(args.choice("--mode", "contact", {"true", "contact", "tapping"}));
  if (scan.mode == physics::ScanMode::true_surface)
    for (const char* opt : {"--tip-radius-m", "--tip-half-angle-deg"})
      if (args.has(opt)) args.fail(std::string(opt) + " has no effect with --mode true (no tip)");
  const double radius = args.number("--tip-radius-m", physics::default_tip_radius_m(*kind), kMinTipRadius_m,
                                    kMaxTipRadius_m);
  if (args.has("--tip-half-angle-deg"))
    scan.tip = physics::TipShape::cone(args.number("--tip-half-angle-deg", 20, kMinHalfAngle_deg, kMaxHalfAngle_deg),
                                       radius);
  else
    scan.tip = physics::TipShape::sphere(radius);
  scan.noise_m = args.number("--noise-m", 0, 0, 1e-6);
  scan.line_offset_m = args.number("--line-offset-m", 0, 0, 1e-6);
  const auto drift = args.numbers("--drift-m", 2, 3, -1e-5, 1e-5);
  if (!drift.empty()) {
    scan.drift_x_m = drift[0];
    scan.drift_y_m = drift[1];
    scan.drift_z_m = drift.size() > 2 ? drift[2] : 0.0;
  }
  scan.seed = spec.seed;
  return req;
}

SimulatedSample simulate_sample(const SampleRequest& request) {
  SimulatedSample out;
  out.request = request;
  out.sample = physics::make_sample(request.spec);
  out.scan = physics::simulate_scan(out.sample, request.scan);
  return out;
}

SimulatedSample simulate_sample(const std::string& kind, const Args& args) {
  const SampleRequest request = sample_request(kind, args);
  try {
    return simulate_sample(request);
  } catch (const InputError& e) {
    args.fail(e.what());  // e.g. "particle 2 overlaps particle 1", with the command's name
  }
}

json::Value sample_summary(const SimulatedSample& s) {
  const physics::SampleSpec& spec = s.request.spec;
  const physics::ScanOptions& scan = s.request.scan;
  json::Value out;
  out["kind"] = physics::sample_kind_name(spec.kind);
  if (spec.kind == physics::SampleKind::digit) out["digit"] = spec.digit;
  out["mode"] = physics::scan_mode_name(scan.mode);
  out["xres"] = s.scan.xres;
  out["yres"] = s.scan.yres;
  out["xreal_m"] = s.scan.xreal_m;
  out["yreal_m"] = s.scan.yreal_m;
  if (scan.mode != physics::ScanMode::true_surface) {
    json::Value tip;
    const bool cone = scan.tip.kind == physics::TipShape::Kind::cone;
    tip["shape"] = cone ? "cone" : "sphere";
    tip["radius_m"] = scan.tip.apex_radius_m;
    if (cone) tip["half_angle_deg"] = scan.tip.half_angle_deg;
    out["tip"] = tip;
  }
  out["noise_m"] = scan.noise_m;
  out["line_offset_m"] = scan.line_offset_m;
  out["drift_m"] = json::Array{scan.drift_x_m, scan.drift_y_m, scan.drift_z_m};
  out["tilt_deg"] = json::Array{spec.tilt_x_deg, spec.tilt_y_deg};
  out["seed"] = static_cast<unsigned long long>(spec.seed);
  const core::HeightStats st = core::stats(s.scan);
  out["z_min"] = st.min;
  out["z_max"] = st.max;
  out["particles"] = json::array(s.sample.particles, kParticleFields);
  if (spec.kind == physics::SampleKind::qdots) out["dots"] = json::array(s.sample.dots, kDotFields);
  return out;
}

}  // namespace telenano::app
