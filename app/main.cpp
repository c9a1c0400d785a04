// telenano: the command line. Dispatches to a subcommand and turns errors
// into one line on stderr and an exit code (DESIGN.md, "The command line").
#include <cstring>
#include <exception>
#include <iostream>

#include "app/commands.hpp"
#include "physics/error.hpp"

namespace {

void print_usage(std::ostream& out) {
  out << "usage: telenano <command> [options]   (telenano <command> --help for each)\n\ncommands:\n";
  for (const auto& c : telenano::app::commands()) {
    out << "  " << c.name;
    for (std::size_t i = std::strlen(c.name); i < 14; ++i) out << ' ';
    out << c.summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace telenano;
  std::string name = argc > 1 ? argv[1] : "";
  if (name.empty()) {
    // With no arguments the main job runs: the desktop app when it exists,
    // the headless demo before that. `gui` and `demo` register themselves.
    for (const char* fallback : {"gui", "demo"})
      for (const auto& c : app::commands())
        if (name.empty() && std::strcmp(c.name, fallback) == 0) name = fallback;
    if (name.empty()) {
      print_usage(std::cout);
      return 0;
    }
  }
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(std::cout);
    return 0;
  }
  for (const auto& c : app::commands()) {
    if (name != c.name) continue;
    app::Argv rest(argv + (argc > 1 ? 2 : 1), argv + argc);
    try {
      return c.run(rest);
    } catch (const InputError& e) {
      std::cerr << "telenano " << name << ": " << e.what() << "\n";
      return 2;
    } catch (const FileError& e) {
      std::cerr << "telenano " << name << ": " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "telenano " << name << ": internal error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "telenano: unknown command '" << name << "' (telenano --help lists them)\n";
  return 2;
}
