#include "app/taskserve/remote_task_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "app/taskserve/task_rig_request.hpp"
#include "haptics/link/height_map_message.hpp"
#include "haptics/link/served_world.hpp"
#include "physics/core/error.hpp"

namespace telenano::taskserve {

using Eigen::Vector2d;

namespace {

std::vector<double> numbers(const json::Value* v, std::size_t n, const char* key) {
  if (!v || !v->is_array() || v->as_array().size() != n)
    throw InputError(std::string("the served world's view: '") + key + "' must be " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json::Value& x : v->as_array()) {
    if (!x.is_number()) throw InputError(std::string("the served world's view: '") + key + "' must hold numbers");
    out.push_back(x.as_number());
  }
  return out;
}

double number(const json::Value& o, const char* key) {
  const json::Value* v = o.find(key);
  if (!v || !v->is_number()) throw InputError(std::string("the served world's view: '") + key + "' must be a number");
  return v->as_number();
}

}  // namespace

tasks::WorldView parse_view(const json::Value& v) {
  tasks::WorldView w;
  w.time_s = number(v, "time_s");
  const auto tip = numbers(v.find("tip_over_sample_m"), 2, "tip_over_sample_m");
  w.tip_over_sample_m = Vector2d(tip[0], tip[1]);
  w.tip_above_substrate_m = number(v, "tip_above_substrate_m");
  const auto st = numbers(v.find("stage_true_m"), 3, "stage_true_m");
  w.stage_true_m = Eigen::Vector3d(st[0], st[1], st[2]);
  const json::Value* ps = v.find("particles");
  if (!ps || !ps->is_array()) throw InputError("the served world's view: 'particles' must be a list");
  for (const json::Value& p : ps->as_array()) {
    const auto q = numbers(&p, 3, "particles");
    w.particles.push_back({Vector2d(q[0], q[1]), q[2]});
  }
  return w;
}

json::Value RemoteTaskWorld::ask(const json::Value& request, std::string* bytes) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string body = slave_.world_request(request);
  max_s_ = std::max(max_s_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  ++requests_;
  bytes_ += double(body.size());
  link::WorldAnswer a = link::split_world_answer(body);
  if (bytes) *bytes = std::move(a.bytes);
  return a.header;
}

tasks::WorldView RemoteTaskWorld::view() {
  json::Value r;
  r["what"] = "view";
  const json::Value h = ask(r);
  const json::Value* v = h.find("view");
  if (!v) throw InputError("the served world's answer has no view");
  return parse_view(*v);
}

core::Image RemoteTaskWorld::om_frame(const std::optional<vision::Roi>& roi, std::uint64_t seed) {
  json::Value r;
  r["what"] = "frame";
  r["roi"] = roi ? json::Value(json::Array{json::Value(roi->x0), json::Value(roi->y0), json::Value(roi->width),
                                           json::Value(roi->height)})
                 : json::Value(nullptr);
  r["seed"] = seed_text(seed);
  std::string pixels;
  const json::Value h = ask(r, &pixels);
  const json::Value *w = h.find("width"), *ht = h.find("height"), *c = h.find("channels");
  if (!w || !ht || !c || !w->is_number() || !ht->is_number() || !c->is_number())
    throw InputError("the served world's frame has no size");
  core::Image img(int(w->as_number()), int(ht->as_number()), int(c->as_number()));
  if (img.width < 1 || img.height < 1 || img.channels < 1 || img.pixels.size() != pixels.size())
    throw InputError("the served world's frame: " + std::to_string(pixels.size()) + " bytes for " +
                     std::to_string(img.width) + " x " + std::to_string(img.height) + " x " +
                     std::to_string(img.channels));
  std::copy(pixels.begin(), pixels.end(), img.pixels.begin());
  return img;
}

core::HeightMap RemoteTaskWorld::afm_image(const Vector2d& center, double size, int pixels,
                                           const physics::ScanOptions& o) {
  if (o.tip.kind != physics::TipShape::Kind::sphere)
    throw InputError("the served world scans with a sphere tip only");
  json::Value r;
  r["what"] = "afm";
  r["center_m"] = json::Array{json::Value(center.x()), json::Value(center.y())};
  r["size_m"] = size;
  r["pixels"] = pixels;
  r["mode"] = o.mode == physics::ScanMode::tapping ? "tapping" : "contact";
  r["tip_radius_m"] = o.tip.apex_radius_m;
  r["noise_m"] = o.noise_m;
  r["seed"] = seed_text(o.seed);
  std::string bytes;
  ask(r, &bytes);
  return link::decode_height_map(bytes);
}

void RemoteTaskWorld::set_soft_limit_past(double contact_z_m) {
  json::Value r;
  r["what"] = "soft_limit";
  r["contact_z_m"] = contact_z_m;
  ask(r);
}

}  // namespace telenano::taskserve
