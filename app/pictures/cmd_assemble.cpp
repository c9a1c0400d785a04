// `telenano assemble (--sample KIND [options] | FILE) --targets FILE -o result.json`:
// the task-based pushing pipeline of thesis Sec. 7.5.2 (calibrations, T1,
// the planner, T3 for every push, the predictive display) run headless on
// the virtual rig (app/tasks/assembly_session.hpp); each particle's final
// position error in the result.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/link_cli.hpp"
#include "haptics/link/link_experiment.hpp"
#include "app/pictures/commands.hpp"
#include "app/cli/params_cli.hpp"
#include "app/cli/push_recording.hpp"
#include "app/cli/sample_options.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/edge/assets.hpp"
#include "app/taskserve/remote_task_world.hpp"
#include "app/taskserve/task_rig_request.hpp"
#include "app/tasks/assembly_session.hpp"
#include "physics/core/error.hpp"
#include "physics/core/file_write.hpp"

namespace telenano::app {

namespace {

// A sample described by `telenano sample`'s JSON summary (its particles,
// size and tilt).
physics::VirtualSample sample_from_summary(const std::string& path) {
  const json::Value doc = json::parse_file(path, 1u << 20, "sample summary");
  auto number = [&](const json::Value& v, const char* key) {
    const json::Value* f = v.find(key);
    if (!f || !f->is_number()) throw FileError(path, std::string("'") + key + "' must be a number");
    return f->as_number();
  };
  physics::SampleSpec spec = physics::default_spec(physics::SampleKind::particles);
  spec.xreal_m = number(doc, "xreal_m");
  spec.yreal_m = number(doc, "yreal_m");
  spec.xres = spec.yres = 64;  // the map itself is not used
  if (const json::Value* t = doc.find("tilt_deg"); t && t->is_array() && t->as_array().size() == 2) {
    spec.tilt_x_deg = t->as_array()[0].as_number();
    spec.tilt_y_deg = t->as_array()[1].as_number();
  }
  const json::Value* ps = doc.find("particles");
  if (!ps || !ps->is_array() || ps->as_array().empty()) throw FileError(path, "'particles' must be a non-empty list");
  for (const json::Value& p : ps->as_array())
    spec.placements.push_back({number(p, "x_m"), number(p, "y_m"), number(p, "radius_m")});
  return physics::make_sample(spec);
}

}  // namespace

int cmd_assemble(const Argv& argv) {
  Args args("telenano assemble", "(--sample KIND [options] | FILE) --targets FILE -o result.json [options]",
            "Push particles of a virtual sample into a pattern with the task-based interface of thesis\n"
            "Sec. 7.5.2, headless (docs/pushing.md): calibrate the OM frame (Eq. 7.14) from a particle tracked in a\n"
            "5x5 stage scan, the surface tilt from two contact-mode lines, the tip position (Eq. 7.15) from a\n"
            "tapping-mode image; park the tip (T1); click every particle and target on the frozen image; plan\n"
            "the order, approach sides and detours; push each (T3, Steps 1-11, Eq. 7.16-7.18, stop on\n"
            "saturation) with the predictive display running, and compare it with the post-push image.\n"
            "FILE is the JSON summary `telenano sample particles` prints. The targets file holds\n"
            "{\"targets_m\": [[x, y], ...]} or {\"line_m\": [[x0, y0], [x1, y1]], \"count\": N} or\n"
            "{\"polyline_m\": [...], \"count\": N} in sample coordinates (metres, from the top-left corner).\n"
            "Writes result.json and prints a JSON summary: {\"max_error_m\", \"rms_error_m\", \"feasible\",\n"
            "\"particles\": [{\"particle\", \"target\", \"error_m\"}], \"output\"} (and \"slave\", as teleop's, with\n"
            "--slave comedi:...).");
  args.positional("FILE", "sample description (the JSON `telenano sample` prints)", false)
      .option("--sample", "KIND", "a virtual sample: particles (default 30 um, 4 particles of R_a)")
      .option("--targets", "FILE", "target points, a line or a pattern (JSON; required)")
      .option("--method", "M", "particle detector: " + vision::detect_method_list() + " (default components)")
      .option("--control", "C", "Step 10 stop: hxy (Eq. 7.13, default) or open (stage travel dL, Eq. 7.18)")
      .option("--click-spread", "F", "simulated clicks within F particle radii of the centre (default 0.5)")
      .option("--calibrate", "BOOL", "run the calibrations (default true); false uses the true frame, tilt, tip")
      .option("--camera-deg", "PHI,GAMMA", "the camera's true rotations of Eq. 7.14 (default 2,2.6)")
      .option("--rig-set", "K=V[,K=V...]", "the rig's true parameters differ from the nominal set by these")
      .option("--images", "DIR", "write the walk-through pictures there")
      .option("--record", "FILE.tnrec",
              "record the session (mode assemble: tip, deflection, every particle each 10 ms, the task steps "
              "and the plan as events; telenano replay)")
      .output("FILE", "result JSON to write (required)");
  add_param_options(args);
  add_sample_options(args);
  args.option("--slave", "SLAVE",
              "sim (default: the virtual rig in process) | comedi:sim | comedi:RIG.json (device sim): T1-T3 drive "
              "the thesis DAQ rig slave, its safety included, on the simulated board whose world is the sample; "
              "the OM frames are that world's (docs/rig.md) | net://HOST:PORT: the same rig at a telenano "
              "task-serve across the link, its frames, scan and truth over the link's TCP (docs/network.md; "
              "--preset by name, --scheme none; the JSON gains \"link\"). nanonis:// is refused: no camera frames");
  add_link_options(args);
  if (!args.parse(argv)) return 0;
  // The one --slave parser first (a malformed text gets its line), then the
  // kinds that have no optical microscope's frames.
  const haptics::SlaveSpec slave = slave_spec(args);
  if (slave.kind == haptics::SlaveKind::nanonis)
    args.fail("--slave " + slave.text +
              ": a Nanonis controller has no camera, and the task-based pipeline needs the optical microscope's "
              "frames (assemble runs on comedi:sim; telenano push --slave pushes on a Nanonis rig; docs/rig.md)");
  const std::optional<link::HostPort> server = net_slave_address(slave.text);
  if (server) {
    if (args.has("--params"))
      args.fail("--slave net://: the slave loads a preset by name: give --preset (default thesis-7.5.4), not --params");
    if (link_scheme(args) != link::Scheme::none)
      args.fail("--scheme " + args.str("--scheme") +
                ": the tasks close their own position loops on the stage; across the link they take --scheme none");
  } else {
    refuse_link_options_without_net(args);
  }
  if (!args.has("--output")) args.fail("an output file is needed: -o result.json");
  if (!args.has("--targets")) args.fail("a targets file is needed: --targets FILE");
  const bool from_sample = args.has("--sample");
  if (from_sample == !args.positionals().empty()) args.fail("give either FILE or --sample KIND");

  tasks::AssemblySetup setup;
  setup.params = has_param_source(args)
                     ? params_from_args(args)
                     : physics::load_params(edge::preset_path("thesis-7.5.4"), param_overrides(args));
  if (auto rig = args.opt_str("--rig-set")) {
    physics::ParamOverrides o = param_overrides(args);
    for (auto& r : physics::parse_overrides(*rig, "command line --rig-set")) o.push_back(r);
    setup.rig_params = physics::load_params(setup.params.origin, o);
  }
  if (from_sample) {
    if (args.str("--sample") != "particles") args.fail("--sample: only 'particles' can be assembled");
    SampleRequest request = sample_request("particles", args);
    physics::SampleSpec& spec = request.spec;
    if (!args.has("--size-m")) spec.xreal_m = spec.yreal_m = 30e-6;
    if (!args.has("--pixels")) spec.xres = spec.yres = 64;
    if (!args.has("--particles-m") && !args.has("--count")) spec.count = 4;
    if (!args.has("--particles-m") && !args.has("--radius-m")) spec.radii_m = {setup.params.particle.radius_m};
    setup.sample = physics::make_sample(spec);
  } else {
    setup.sample = sample_from_summary(args.positional_at(0));
  }
  setup.targets_m = tasks::read_targets(args.str("--targets"));
  if (setup.targets_m.size() > setup.sample.particles.size())
    args.fail("--targets: " + std::to_string(setup.targets_m.size()) + " targets but the sample has " +
              std::to_string(setup.sample.particles.size()) + " particles");
  const std::string method = args.choice("--method", "components", {"threshold", "components", "ellipse"});
  setup.method = *vision::parse_detect_method(method);
  setup.control = args.choice("--control", "hxy", {"hxy", "open"}) == "hxy" ? tasks::PushControl::hxy
                                                                           : tasks::PushControl::open;
  setup.click_spread = args.number("--click-spread", 0.5, 0.0, 1.0);
  setup.calibrate = args.boolean("--calibrate", true);
  const auto cam = args.numbers("--camera-deg", 2, 2, -45, 45);
  setup.camera = cam.empty() ? vision::thesis_camera() : vision::thesis_camera(cam[0], cam[1]);
  setup.seed = std::uint64_t(args.integer("--seed", 1, 0, (1LL << 53)));
  setup.images_dir = args.str("--images");
  if (slave.kind == haptics::SlaveKind::comedi) setup.daq_rig = haptics::load_slave_rig(slave, rig_path_of(slave));

  // Across the link: the task-serve builds this setup's rig; the tasks drive
  // it through the link and see it through the remote world.
  std::unique_ptr<NetSession> net;
  std::unique_ptr<taskserve::RemoteTaskWorld> remote;
  if (server) {
    taskserve::TaskRigNames names;
    names.preset = args.str("--preset", "thesis-7.5.4");
    names.set = args.str("--set", "");
    names.rig_set = args.str("--rig-set", "");
    const link::SchemeParams scheme =
        link::scenario_scheme_params(haptics::scenario_setup("touch-si"), link::Scheme::none);
    net = open_net_procedure(args, *server, scheme, taskserve::task_rig_request(setup, names), setup.params, {}, 0,
                             true);
    remote = std::make_unique<taskserve::RemoteTaskWorld>(*net->slave);
    setup.remote_slave = net->slave.get();
    setup.remote_world = remote.get();
    setup.remote_soft_limit = [w = remote.get()](double contact_z_m) { w->set_soft_limit_past(contact_z_m); };
  }

  std::unique_ptr<PushSessionRecorder> recorder;
  if (auto record = args.opt_str("--record")) {
    json::Value meta;
    meta["mode"] = "assemble";
    meta["preset"] = setup.params.origin;
    recorder = std::make_unique<PushSessionRecorder>(*record, meta);  // refused before the run
  }
  tasks::AssemblySession session(setup);
  std::string activity;
  std::vector<SessionParticle> tracked;
  auto record_tick = [&](const tasks::SessionProgress& s) {
    if (s.activity != activity) {
      activity = s.activity;
      json::Value e;
      e["kind"] = "task";
      e["activity"] = activity;
      recorder->event(s.time_s, e);
    }
    tracked.resize(s.particles.size());
    for (std::size_t i = 0; i < s.particles.size(); ++i) tracked[i].center_m = s.particles[i].center_m;
    recorder->add(s.time_s, s.tip_over_sample_m, s.tip_height_m, s.deflection_V, tracked, s.pushing);
    return true;
  };
  constexpr double kRecordInterval_s = 0.01;
  tasks::AssemblyResult result = recorder ? session.run(record_tick, kRecordInterval_s) : session.run();
  if (recorder) {
    // The end: the particles where the run left them, and the plan.
    const tasks::WorldView end = session.world().view();
    const auto& ps = end.particles;
    tracked.resize(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) tracked[i].center_m = ps[i].center_m;
    const double t_end = session.stage().read().time_s;
    json::Value plan;
    plan["kind"] = "plan";
    if (const json::Value* p = result.report.find("plan")) plan["plan"] = *p;
    recorder->event(t_end, plan);
    recorder->add(t_end, end.tip_over_sample_m, end.tip_above_substrate_m, session.stage().read().deflection_V,
                  tracked, -1);
    recorder->close();
  }
  const std::string path = args.str("--output");
  result.report["output"] = path;
  if (haptics::SlaveDevice* rig = session.slave()) result.report["slave"] = slave_json(rig->status());
  if (net) {
    net->slave->close();  // the session's end: the slave retreats, its summary comes back
    json::Value l = link_json(*net->slave, net->server, net->scheme, net->emulator);
    l["world_requests"] = static_cast<long long>(remote->requests());
    l["world_bytes"] = remote->bytes_received();
    l["world_max_request_s"] = remote->max_request_s();
    result.report["link"] = l;
  }
  core::write_file_atomically(path, result.report.dump_pretty() + "\n");
  json::Value summary;
  summary["feasible"] = result.feasible;
  const json::Value* plan = result.report.find("plan");  // none when a fault stopped the calibrations
  if (const json::Value* why = plan ? plan->find("why") : nullptr) summary["why"] = *why;
  summary["max_error_m"] = result.max_error_m;
  summary["rms_error_m"] = result.rms_error_m;
  json::Array ps;
  if (const json::Value* parts = result.report.find("particles"))
    for (const json::Value& p : parts->as_array()) {
      json::Value q;
      for (const char* k : {"particle", "target", "error_m"})
        if (const json::Value* v = p.find(k)) q[k] = *v;
      ps.push_back(q);
    }
  summary["particles"] = ps;
  summary["output"] = path;
  if (const json::Value* rig = result.report.find("slave")) summary["slave"] = *rig;
  if (const json::Value* l = result.report.find("link")) summary["link"] = *l;
  std::cout << summary.dump() << "\n";
  if (result.slave_fault) {
    std::cerr << "telenano assemble: --slave " << slave.text << ": the rig latched a fault and retreated: "
              << session.slave()->status().fault_message << "\n";
    return 1;
  }
  if (!result.feasible) {
    const json::Value* why = plan ? plan->find("why") : nullptr;
    std::cerr << "telenano assemble: no feasible plan: " << (why ? why->as_string() : "unknown") << "\n";
    return 2;
  }
  return 0;
}

}  // namespace telenano::app
