// The telenano subcommands of the command line. Each lives in its own
// cmd_<name>.cpp, takes the arguments after its name and returns the process
// exit code: 0 success, 2 bad input (usage, parameter or file; one line on
// stderr), 1 an internal error. app/main.cpp holds the table that names and
// groups them (with `gui` from app/gui, `bench` from app/bench and the
// picture commands from app/pictures).
#pragma once

#include <string>
#include <vector>

namespace telenano::app {

using Argv = std::vector<std::string>;

int cmd_version(const Argv& args);
int cmd_force_curve(const Argv& args);
int cmd_stage_step(const Argv& args);
int cmd_sample(const Argv& args);
int cmd_info(const Argv& args);
int cmd_convert(const Argv& args);
int cmd_scaling(const Argv& args);
int cmd_teleop(const Argv& args);
int cmd_forces(const Argv& args);
int cmd_contact(const Argv& args);
int cmd_replay(const Argv& args);
int cmd_push(const Argv& args);
int cmd_tribology(const Argv& args);
int cmd_slave_serve(const Argv& args);

}  // namespace telenano::app
