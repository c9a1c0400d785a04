// telenano version: the version as JSON.
#include <iostream>

#include "app/cli/cli_args.hpp"
#include "app/cli/commands.hpp"

namespace telenano::app {

int cmd_version(const Argv& argv) {
  Args args("telenano version", "", "Print the telenano version as JSON.");
  if (!args.parse(argv)) return 0;
  std::cout << "{\"version\": \"" TELENANO_VERSION "\"}\n";
  return 0;
}

}  // namespace telenano::app
