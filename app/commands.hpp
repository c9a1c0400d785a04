// The telenano subcommands. Each lives in its own cmd_<name>.cpp, takes the
// arguments after its name and returns the process exit code:
//   0 success, 2 bad input (usage, parameter or file; one line on stderr),
//   1 an internal error.
#pragma once

#include <string>
#include <vector>

namespace telenano::app {

using Argv = std::vector<std::string>;

struct Command {
  const char* name;
  int (*run)(const Argv& args);
  const char* summary;
};

// The table main() dispatches on, in the order `telenano --help` lists them.
const std::vector<Command>& commands();

int cmd_version(const Argv& args);
int cmd_force_curve(const Argv& args);
int cmd_stage_step(const Argv& args);
int cmd_bench(const Argv& args);
int cmd_snapshot(const Argv& args);
int cmd_sample(const Argv& args);
int cmd_demo(const Argv& args);
int cmd_info(const Argv& args);
int cmd_convert(const Argv& args);
int cmd_scaling(const Argv& args);
int cmd_teleop(const Argv& args);
int cmd_forces(const Argv& args);
int cmd_contact(const Argv& args);
int cmd_replay(const Argv& args);
int cmd_push(const Argv& args);
int cmd_tribology(const Argv& args);
int cmd_assemble(const Argv& args);
int cmd_gui(const Argv& args);

}  // namespace telenano::app
