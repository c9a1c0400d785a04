// telenano: the command line's one front. The table below names every
// subcommand, in the groups `telenano --help` shows (the README's command
// table); main() dispatches to one and turns errors into one line on stderr
// and an exit code (DESIGN.md, "The command line"): every byte of a message
// made printable, and a result that could not reach stdout a failure.
//
// Start-up (docs/architecture.md): this file is built into three executables
// of build/bin. `telenano` (the front) holds the commands whose components
// use no GL, OpenCV or GLFW and starts in a few milliseconds; a command marked
// IN_RENDER (offscreen GL, OpenCV: telenano-render) or IN_GUI (GLFW + ImGui:
// telenano-gui) is handed to that sibling by exec, with the same arguments,
// so its exit code and its one-line errors are the sibling's own.
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/bench/bench.hpp"
#include "app/cli/commands.hpp"
#include "app/gui/cmd_gui.hpp"
#include "app/pictures/commands.hpp"
#include "app/taskserve/commands.hpp"
#include "app/training/cmd_train.hpp"
#include "physics/core/error.hpp"
#include "physics/core/utf8.hpp"

namespace {

using telenano::app::Argv;

// The executable that holds a command.
enum class Home { front, render, gui };
const char* executable_name(Home home) {
  return home == Home::render ? "telenano-render" : home == Home::gui ? "telenano-gui" : "telenano";
}

// A command's home and, when this executable holds it, its function (a plain
// function in the table is a front command, linked everywhere).
struct Runner {
  Home home = Home::front;
  int (*run)(const Argv& args) = nullptr;
  Runner(int (*f)(const Argv&)) : run(f) {}  // NOLINT: implicit on purpose
  Runner(Home h, int (*f)(const Argv&)) : home(h), run(f) {}
};
#ifdef TELENANO_IN_RENDER
#define IN_RENDER(f) Runner(Home::render, f)
#else
#define IN_RENDER(f) Runner(Home::render, nullptr)
#endif
#ifdef TELENANO_IN_GUI
#define IN_GUI(f) Runner(Home::gui, f)
#else
#define IN_GUI(f) Runner(Home::gui, nullptr)
#endif

struct Command {
  const char* name;
  Runner runner;
  const char* summary;
};

struct CommandGroup {
  const char* title;
  std::vector<Command> commands;
};

const std::vector<CommandGroup>& command_groups() {
  using namespace telenano::app;
  static const std::vector<CommandGroup> groups = {
      {"the app",
       {{"gui", IN_GUI(cmd_gui), "the desktop app (also `telenano` alone): 3-D/2-D/OM views, virtual master, live plots"},
        {"demo", IN_RENDER(cmd_demo), "headless demo: simulated scan of latex particles -> out/demo-scan.gwy, and its info"}}},
      {"files and samples",
       {{"info", cmd_info, "describe a height-map file (.gwy .gsf .txt .png .tif, vendor formats via Gwyddion)"},
        {"convert", cmd_convert, "convert a height-map file between formats, optionally levelled"},
        {"sample", cmd_sample, "virtual sample and its simulated AFM scan, written to a file"}}},
      {"pictures",
       {{"snapshot", IN_RENDER(cmd_snapshot), "render the 3-D/2-D/OM views of a file or virtual sample to a PNG (offscreen)"}}},
      {"physics",
       {{"forces", cmd_forces, "surface forces (vdW, capillary, electrostatic) against the separation, CSV"},
        {"contact", cmd_contact, "contact mechanics (Hertz, DMT, JKR, Maugis-Dugdale): pull-off, radii, curve"},
        {"force-curve", cmd_force_curve,
         "approach-retract force curve of a parameter set and contact model (CSV + JSON)"},
        {"stage-step", cmd_stage_step, "step response of one piezo-stage axis (CSV + settling time JSON)"}}},
      {"teleoperation",
       {{"scaling", cmd_scaling, "teleoperation scaling factors, step counts and scan-speed limit (JSON)"},
        {"teleop", cmd_teleop, "scaled bilateral teleoperation scenarios of the thesis (log CSV, JSON summary)"},
        {"replay", cmd_replay, "replay a session recording of the app headless: summary JSON, signals CSV"},
        {"slave-serve", cmd_slave_serve,
         "serve a slave over the network link: one master, observers; authenticated UDP + TCP (docs/network.md)"},
        {"task-serve", IN_RENDER(cmd_task_serve),
         "serve the task rig of assemble over the network link: its DAQ rig slave, OM frames, AFM scan (docs/network.md)"}}},
      {"pushing",
       {{"push", cmd_push, "simulate pushing a particle (Ch. 7): histories CSV, shear point, behaviour, conditions JSON"},
        {"tribology", cmd_tribology,
         "tribology from a zeta_z(t) trace: shearing peaks, mu_s, shear force, a*, behaviour"},
        {"assemble", IN_RENDER(cmd_assemble),
         "task-based pushing on the virtual rig (Sec. 7.5.2): calibrations, T1-T3, planner, predictive display; "
         "errors"}}},
      {"the rig",
       {{"rig", cmd_rig, "check a rig file against its DAQ board or Nanonis controller (JSON)"},
        {"rig-sim", cmd_rig_sim, "a Nanonis-protocol server over the Nano Simulator (a virtual AFM)"},
        {"calibrate", cmd_calibrate, "calibrate a cantilever (deflection S, spring constant) or the stage on a slave"}}},
      {"training",
       {{"train", IN_RENDER(cmd_train),
         "the training course: list exercises, run an attempt (scored, recorded in SQLite), progress, report"}}},
      {"tools",
       {{"bench", IN_RENDER(cmd_bench), "run the speed benchmarks (JSON figures)"},
        {"version", cmd_version, "print the version"}}},
  };
  return groups;
}

const Command* find_command(const std::string& name) {
  for (const auto& group : command_groups())
    for (const auto& c : group.commands)
      if (name == c.name) return &c;
  return nullptr;
}

void print_usage(std::ostream& out) {
  out << "usage: telenano <command> [options]   (telenano <command> --help for each)\n";
  for (const auto& group : command_groups()) {
    out << "\n" << group.title << ":\n";
    for (const auto& c : group.commands) {
      out << "  " << c.name;
      for (std::size_t i = std::strlen(c.name); i < 14; ++i) out << ' ';
      out << c.summary << "\n";
    }
  }
}

// The one error line: "telenano CMD: what", every byte of it printable.
void print_error(const std::string& name, const std::string& what) {
  std::cerr << "telenano " << telenano::core::printable(name) << ": " << telenano::core::printable(what) << "\n";
}

// A result that did not reach stdout (a full disk, /dev/full, a closed pipe
// reader) is a failure: flush and close stdout and say so.
int with_stdout_checked(const std::string& name, int code) {
  errno = 0;
  std::cout.flush();
  int err = errno;  // the first failure's reason (a later call may find nothing left to write)
  const bool stream_ok = bool(std::cout);
  const bool flushed = std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (!err) err = errno;
  const bool closed = std::fclose(stdout) == 0;
  if (!err) err = errno;
  if ((stream_ok && flushed && closed) || code != 0) return code;
  print_error(name, std::string("cannot write the result to standard output: ") +
                        (err ? std::strerror(err) : "write error"));
  return 2;
}

// The address space a sibling needs just to be mapped by the dynamic loader
// (VmPeak of `telenano-render --help` 272 MiB, `telenano-gui --help` 332 MiB,
// Debian 12, measured 2026-12; a little under). Below it the loader fails
// (exit 127, its own words about a library), so the front says it in one line.
std::uint64_t load_address_space_bytes(Home home) {
  return (home == Home::gui ? std::uint64_t(320) : std::uint64_t(260)) << 20;
}

// "" or why `home` cannot start under this process's address-space limit (ulimit -v).
std::string address_space_refusal(Home home) {
  struct rlimit lim {};
  if (::getrlimit(RLIMIT_AS, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return "";
  const std::uint64_t need = load_address_space_bytes(home);
  if (std::uint64_t(lim.rlim_cur) >= need) return "";
  return std::string("the address-space limit (ulimit -v ") + std::to_string(lim.rlim_cur >> 10) + ") is below the " +
         std::to_string(need >> 20) + " MiB that " + executable_name(home) +
         " needs to load its libraries (OpenGL, OpenCV); raise it";
}

// The environment of a sibling: ours, with glibc's malloc asked to back
// its heap with transparent huge pages (glibc.malloc.hugetlb=1, advice
// only). On this kind of virtual machine a 4 KiB page fault costs
// microseconds and Mesa's llvmpipe, the height-map textures and the sample
// simulation touch tens of MB fresh: a 320x240 snapshot took 385-500 ms
// of CPU and 14 700 page faults without, 280-290 ms and 6 000 with
// (docs/visulator.md, `telenano bench snapshot`). A user's own
// GLIBC_TUNABLES are kept; one naming hugetlb is left as it is.
std::vector<std::string> sibling_environment() {
  std::vector<std::string> env;
  bool tunables_seen = false;
  for (char** e = environ; *e; ++e) {
    std::string entry = *e;
    if (entry.rfind("GLIBC_TUNABLES=", 0) == 0) {
      tunables_seen = true;
      if (entry.find("glibc.malloc.hugetlb") == std::string::npos)
        entry += (entry.size() > 15 ? ":" : "") + std::string("glibc.malloc.hugetlb=1");
    }
    env.push_back(std::move(entry));
  }
  if (!tunables_seen) env.push_back("GLIBC_TUNABLES=glibc.malloc.hugetlb=1");
  return env;
}

// Replaces this process by the sibling executable that holds `command`
// (same folder as this one), passing the arguments on. Returns only when
// the exec fails.
int exec_sibling(const Command& command, int argc, char** argv) {
  if (const std::string why = address_space_refusal(command.runner.home); !why.empty()) {
    std::cerr << "telenano " << command.name << ": " << why << "\n";
    return 2;
  }
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string path = (self.parent_path() / executable_name(command.runner.home)).string();
  std::vector<char*> args{const_cast<char*>(path.c_str()), const_cast<char*>(command.name)};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  // OpenCV's core (in both siblings) loads OpenBLAS, which starts a worker
  // thread per core at load time, each getting a 128 MB buffer. telenano needs
  // no threaded BLAS, and under an address-space limit (ulimit -v) a worker
  // that cannot get its buffer retries for ever and exit() waits for it: the
  // command hung after its one-line error (issue 13). One thread: no workers.
  ::setenv("OPENBLAS_NUM_THREADS", "1", 0);
  std::vector<std::string> env = sibling_environment();
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  if (!ec) ::execve(path.c_str(), args.data(), envp.data());
  std::cerr << "telenano " << command.name << ": internal error: cannot start " << path << ": "
            << (ec ? ec.message() : std::strerror(errno)) << "\n";
  return 1;
}

// A sibling started directly (not by the front, which sets it) under an
// address-space limit without OPENBLAS_NUM_THREADS: OpenBLAS's workers,
// started at load, may never get their buffers and exit() would wait for
// them for ever (see exec_sibling). Start again with one BLAS thread; the
// stuck workers end with the exec. Without a limit nothing happens.
void restart_with_one_blas_thread_if_limited(char** argv) {
#if defined(TELENANO_IN_RENDER) || defined(TELENANO_IN_GUI)
  struct rlimit lim {};
  if (std::getenv("OPENBLAS_NUM_THREADS") || ::getrlimit(RLIMIT_AS, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY)
    return;
  ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
  ::execv("/proc/self/exe", argv);  // returns only on failure: carry on as we are
#else
  (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  using namespace telenano;
  // Under a file-size limit (ulimit -f) a write fails with EFBIG and is
  // reported like any other write error, instead of SIGXFSZ killing us.
  std::signal(SIGXFSZ, SIG_IGN);
  restart_with_one_blas_thread_if_limited(argv);
  // One malloc arena: glibc reserves 64 MiB of address space for each thread
  // that allocates (llvmpipe's, the loop's), so a snapshot peaked at 727 MB
  // of address space, 400 MB with one arena; under ulimit -v that decides
  // whether it runs. No thread here allocates in a hot loop.
  ::mallopt(M_ARENA_MAX, 1);
  // With no arguments the main job runs: the desktop app.
  std::string name = argc > 1 ? argv[1] : "gui";
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(std::cout);
    return with_stdout_checked("--help", 0);
  }
  const Command* command = find_command(name);
  if (!command) {
    std::cerr << "telenano: unknown command '" << core::printable(name) << "' (telenano --help lists them)\n";
    return 2;
  }
  if (!command->runner.run) return exec_sibling(*command, argc, argv);
  app::Argv rest(argv + (argc > 1 ? 2 : 1), argv + argc);
  int code = 0;
  try {
    code = command->runner.run(rest);
  } catch (const InputError& e) {
    print_error(name, e.what());
    code = 2;
  } catch (const FileError& e) {
    print_error(name, e.what());
    code = 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder that cannot be made or read: the user's path, not our bug.
    print_error(name, e.path1().string() + ": " + e.code().message());
    code = 2;
  } catch (const std::exception& e) {
    print_error(name, std::string("internal error: ") + e.what());
    code = 1;
  }
  return with_stdout_checked(name, code);
}
