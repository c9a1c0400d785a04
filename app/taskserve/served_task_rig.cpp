#include "app/taskserve/served_task_rig.hpp"

#include <cmath>
#include <limits>

#include "app/tasks/task_world.hpp"
#include "haptics/link/height_map_message.hpp"
#include "physics/core/error.hpp"

namespace telenano::taskserve {

using Eigen::Vector2d;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json::Value pair(double a, double b) { return json::Array{json::Value(a), json::Value(b)}; }

double number(const json::Value& r, const char* key, double lo, double hi) {
  const json::Value* v = r.find(key);
  if (!v || !v->is_number() || !(v->as_number() >= lo && v->as_number() <= hi))
    throw InputError(std::string("world request: '") + key + "' must be a number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v->as_number();
}

Vector2d point(const json::Value& r, const char* key) {
  const json::Value* v = r.find(key);
  if (!v || !v->is_array() || v->as_array().size() != 2 || !v->as_array()[0].is_number() ||
      !v->as_array()[1].is_number() || !std::isfinite(v->as_array()[0].as_number()) ||
      !std::isfinite(v->as_array()[1].as_number()))
    throw InputError(std::string("world request: '") + key + "' must be two finite numbers");
  return Vector2d(v->as_array()[0].as_number(), v->as_array()[1].as_number());
}

}  // namespace

ServedTaskRig::ServedTaskRig(const TaskRigRequest& request, const haptics::RigConfig& rig_file)
    : request_(request), rig_file_(rig_file), pending_soft_limit_(kNaN) {
  rig_ = std::make_unique<tasks::VirtualTaskRig>(request_.rig);
  daq_ = tasks::open_rig_daq(*rig_, rig_file_, request_.seed);
}

ServedTaskRig::~ServedTaskRig() = default;

haptics::SlaveSample ServedTaskRig::read() noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  return slave().read();
}

haptics::SlaveSample ServedTaskRig::measure() {
  std::lock_guard<std::mutex> lock(mutex_);
  return slave().measure();
}

void ServedTaskRig::advance(double t_s, double dt_s) noexcept {
  const double limit = pending_soft_limit_.exchange(kNaN);
  if (std::isfinite(limit)) slave().set_soft_limit(limit);
  std::lock_guard<std::mutex> lock(mutex_);
  slave().advance(t_s, dt_s);
}

json::Value ServedTaskRig::view_json() {
  const tasks::WorldView v = tasks::view_of(*rig_);
  json::Value o;
  o["time_s"] = v.time_s;
  o["tip_over_sample_m"] = pair(v.tip_over_sample_m.x(), v.tip_over_sample_m.y());
  o["tip_above_substrate_m"] = v.tip_above_substrate_m;
  o["stage_true_m"] = json::Array{json::Value(v.stage_true_m.x()), json::Value(v.stage_true_m.y()),
                                  json::Value(v.stage_true_m.z())};
  json::Array ps;
  for (const tasks::RigParticle& p : v.particles)
    ps.push_back(json::Array{json::Value(p.center_m.x()), json::Value(p.center_m.y()), json::Value(p.radius_m)});
  o["particles"] = ps;
  return o;
}

std::string ServedTaskRig::answer(const json::Value& request) {
  const json::Value* what = request.find("what");
  const std::string kind = what && what->is_string() ? what->as_string() : std::string();
  json::Value header;
  header["what"] = kind;
  if (kind == "view") {
    std::lock_guard<std::mutex> lock(mutex_);
    header["view"] = view_json();
    return link::join_world_answer(header);
  }
  if (kind == "frame") {
    std::optional<vision::Roi> roi;
    if (const json::Value* r = request.find("roi"); r && !r->is_null()) {
      if (!r->is_array() || r->as_array().size() != 4) throw InputError("world request: 'roi' must be [x0, y0, w, h]");
      int v[4];
      for (int i = 0; i < 4; ++i) {
        const json::Value& x = r->as_array()[std::size_t(i)];
        if (!x.is_number() || !(std::abs(x.as_number()) <= 8192)) throw InputError("world request: 'roi' out of range");
        v[i] = int(x.as_number());
      }
      roi = vision::Roi{v[0], v[1], v[2], v[3]};
    }
    const std::uint64_t seed = parse_seed(request.find("seed"), "world request");
    Vector2d tip;
    std::vector<core::ParticleState> particles;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      header["view"] = view_json();
      tip = rig_->tip_over_sample_m();
      particles = rig_->particle_states();
    }
    const core::Image img = vision::render_om_frame(request_.camera, tip, particles, roi, seed);
    header["width"] = img.width;
    header["height"] = img.height;
    header["channels"] = img.channels;
    return link::join_world_answer(header, std::string(img.pixels.begin(), img.pixels.end()));
  }
  if (kind == "afm") {
    const Vector2d center = point(request, "center_m");
    const double size = number(request, "size_m", 1e-7, 1e-3);
    const int pixels = int(number(request, "pixels", 8, 1024));
    physics::ScanOptions scan;
    const json::Value* mode = request.find("mode");
    if (!mode || !mode->is_string() || (mode->as_string() != "tapping" && mode->as_string() != "contact"))
      throw InputError("world request: 'mode' must be tapping or contact");
    scan.mode = mode->as_string() == "tapping" ? physics::ScanMode::tapping : physics::ScanMode::contact;
    scan.tip = physics::TipShape::sphere(number(request, "tip_radius_m", 1e-10, 1e-5));
    scan.noise_m = number(request, "noise_m", 0, 1e-6);
    scan.seed = parse_seed(request.find("seed"), "world request");
    core::HeightMap surface;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      header["view"] = view_json();
      surface = rig_->true_surface(center, size, pixels);
    }
    return link::join_world_answer(header,
                                   link::encode_height_map(physics::simulate_scan(surface, scan, request_.rig.substrate)));
  }
  if (kind == "soft_limit") {
    const double z = number(request, "contact_z_m", -1, 1);
    const double limit = z + rig_file_.limits.beyond_contact_m;
    pending_soft_limit_.store(limit);
    std::lock_guard<std::mutex> lock(mutex_);
    header["view"] = view_json();
    header["soft_limit_z_m"] = limit;
    return link::join_world_answer(header);
  }
  throw InputError("world request: 'what' must be view, frame, afm or soft_limit");
}

}  // namespace telenano::taskserve
