// `telenano slave-serve`: the slave's side of the network link
// (haptics/link/slave_server.hpp, docs/network.md). Prints one JSON line when
// it listens, one per session when it ends, one when it stops.
#include <memory>
#include <optional>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/link_cli.hpp"
#include "app/cli/sample_options.hpp"
#include "app/cli/serve_cli.hpp"
#include "app/cli/slave_cli.hpp"
#include "app/edge/assets.hpp"
#include "haptics/link/slave_server.hpp"
#include "haptics/session/scenarios.hpp"
#include "haptics/session/tactile_surface.hpp"
#include "haptics/slaves/nano_simulator_slave.hpp"
#include "haptics/slaves/procedures.hpp"
#include "haptics/slaves/slave_factory.hpp"
#include "physics/core/error.hpp"

namespace telenano::app {

namespace {

// The slave of a session, of any kind of the one slave parser
// (haptics/slaves/slave_factory.hpp) but net://: the server's preset (or the
// master's), the master's overrides, and the scenario's gap, preload and
// sample when the master names one; otherwise the server's --sample under
// the tip. A rig slave (comedi:..., nanonis://...) is opened with its rig
// file and approached first, as teleop does with one (docs/rig.md): the
// approach sets its soft limit past the contact, and the rig keeps its own
// slew and range limits and its own retreat whatever the link does.
class SessionSlaveFactory {
 public:
  SessionSlaveFactory(haptics::SlaveSpec spec, std::string preset, const core::HeightMap* sample)
      : spec_(std::move(spec)), preset_(std::move(preset)), sample_(sample) {}

  std::unique_ptr<haptics::SlaveDevice> open(const json::Value& request) {
    auto text = [&](const char* key) -> std::string {
      const json::Value* v = request.find(key);
      return v && v->is_string() ? v->as_string() : std::string();
    };
    std::string preset = text("preset");
    if (!preset_.empty() && !preset.empty() && preset != preset_)
      throw InputError("this slave runs preset '" + preset_ + "', the master asked for '" + preset + "'");
    if (!preset_.empty()) preset = preset_;
    if (preset.empty()) preset = "thesis-6.7.1";
    physics::ParamOverrides overrides;
    if (const std::string set = text("set"); !set.empty()) overrides = physics::parse_overrides(set, "the master's set");
    params_ = physics::load_params(edge::preset_path(preset), overrides);
    haptics::NanoSimulatorOptions options;
    std::optional<haptics::ScenarioSetup> scenario;
    if (const std::string name = text("scenario"); !name.empty()) {
      scenario = haptics::scenario_setup(name);
      options = haptics::scenario_slave_options(*scenario, params_, surface_);
    } else if (sample_) {
      options.surface = sample_;
      options.x0_m = sample_->xoff_m + sample_->xreal_m / 2;
      options.y0_m = sample_->yoff_m + sample_->yreal_m / 2;
    }
    if (const json::Value* seed = request.find("seed"); seed && seed->is_number())
      options.seed = static_cast<std::uint64_t>(seed->as_number());
    if (spec_.kind == haptics::SlaveKind::sim) return std::make_unique<haptics::NanoSimulatorSlave>(params_, options);

    haptics::SlaveSetup setup;
    setup.params = &params_;
    setup.sim = options;
    setup.truth = params_;
    if (const json::Value* seed = request.find("seed"); seed && seed->is_number())
      setup.simulated_seed = static_cast<std::uint64_t>(seed->as_number());
    haptics::OpenedSlave opened = haptics::open_slave(spec_, rig_path_of(spec_), setup);
    // The approach to the scenario's gap (or preload); without a scenario, kDefaultGap_m.
    haptics::ProcedureClock clock(*opened.device);
    const double gap_m = scenario ? scenario->initial_gap_m : kDefaultGap_m;
    const double preload_N = scenario ? scenario->preload_N : 0;
    haptics::approach_surface(*opened.device, clock, opened.rig.approach, opened.rig.limits, gap_m, preload_N);
    return std::move(opened.device);
  }

 private:
  static constexpr double kDefaultGap_m = 100e-9;
  haptics::SlaveSpec spec_;
  std::string preset_;
  const core::HeightMap* sample_;
  physics::Params params_;
  core::HeightMap surface_;  // a tactile scenario's surface (outlives its session's slave)
};

}  // namespace

int cmd_slave_serve(const Argv& argv) {
  Args args("telenano slave-serve",
            "--listen HOST:PORT [--slave sim|comedi:RIG.json|nanonis://...] [--preset P] [--sample KIND ...] [--key-file FILE] [--sessions N]",
            "Serve a slave over the network link (docs/network.md): one controlling master at a time\n"
            "(telenano teleop --slave net://HOST:PORT) and up to --max-observers observers (telenano gui\n"
            "--observe HOST:PORT). UDP carries the haptic stream, TCP the set-up, commands and images; every\n"
            "datagram and message is authenticated (ChaCha20-Poly1305, keys from HKDF-SHA256 over the\n"
            "pre-shared key). A listen address beyond loopback requires --key-file. The slave retreats (holds,\n"
            "then moves z away from the sample, latched) when the link dies (3 heartbeats) or the session ends.\n"
            "Prints one JSON line when it listens ({\"listening\", \"tcp_port\", \"udp_port\", ...}), one per\n"
            "session when it ends and one when it stops (SIGINT, SIGTERM, or after --sessions). The task rig\n"
            "of assemble --slave net:// is served by telenano task-serve.");
  add_serve_options(args);
  args.option("--slave", "SLAVE", "the slave served: sim (the Nano Simulator, default), comedi:RIG.json, comedi:sim,\n"
              "nanonis://HOST:PORT[?rig=RIG.json&cal=CAL.json] (docs/rig.md; approached to the master's scenario gap\n"
              "first); not net://")
      .option("--preset", "NAME", "the simulator's parameter set (default: the one the master asks for)")
      .option("--sample", "KIND", "a virtual sample under the tip (" + sample_kind_help() + ")");
  add_sample_options(args);
  if (!args.parse(argv)) return 0;
  const std::string slave = args.str("--slave", "sim");
  const haptics::SlaveSpec spec = haptics::parse_slave_spec(slave);
  if (spec.kind == haptics::SlaveKind::net)
    args.fail("--slave " + slave + ": slave-serve serves a slave, not another slave-serve (no chaining of net://)");

  link::SlaveServerConfig config = serve_config(args);
  config.slave_kind = haptics::slave_kind_name(spec.kind);

  // The sample under the tip (and the observers' image): the surface the tip can reach.
  std::unique_ptr<core::HeightMap> sample;
  if (auto kind = args.opt_str("--sample")) {
    const SampleRequest request = sample_request(*kind, args);
    const physics::Params nominal = physics::load_params(edge::preset_path(args.str("--preset", "thesis-6.7.1")));
    sample = std::make_unique<core::HeightMap>(
        haptics::reachable_surface(request.spec, nominal.tip.radius_m, nominal.tip.half_angle_deg));
  }
  config.sample = sample.get();
  auto factory = std::make_shared<SessionSlaveFactory>(spec, args.str("--preset"), sample.get());
  config.open_slave = [factory](const json::Value& request) { return factory->open(request); };
  json::Value hello;
  hello["preset"] = args.has("--preset") ? json::Value(args.str("--preset")) : json::Value(nullptr);
  return run_slave_server(config, slave, hello);
}

}  // namespace telenano::app
