// The app's script actions (`do NAME ARGS...` in `telenano gui --script`,
// app/gui/script.hpp) as one table: each action's arguments, which of them
// are numbers and their bounds. The script parser checks every `do` line
// against it, so a malformed line is refused with its line number before
// the window opens (numbers as strictly as the command line parses them,
// app/cli/cli_args.hpp: the whole word, finite, within the bounds); the app
// checks again before it runs one. The modes run them (GuiMode::action).
//
// Adding an action: a row in kActions (script_actions.cpp) and its branch
// in the action() of the mode (or the session, or the app) that owns it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace telenano::app::gui {

// "" when `args` suit action `name`, else why not (one line, naming the
// action, the argument and what was expected).
std::string check_action(const std::string& name, const std::vector<std::string>& args);

// Argument `i` as a number, after check_action() passed (the table made it one).
double action_number(const std::vector<std::string>& args, std::size_t i);

// The actions' names, for messages: "mode, scenario, finger, ...".
std::string action_names();

}  // namespace telenano::app::gui
