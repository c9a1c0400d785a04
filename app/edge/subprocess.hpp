// Running a helper program (Gwyddion) without a shell: argv as given, stdin
// from /dev/null, stdout and stderr into a log file, a wall-clock timeout
// after which the whole process group is killed.
#pragma once

#include <string>
#include <vector>

namespace telenano::edge {

struct ProcessResult {
  bool started = false;    // false: the program could not be run at all
  bool timed_out = false;  // killed after the timeout
  int exit_code = -1;      // when it exited normally
  int signal = 0;          // when a signal ended it
  std::string error;       // why it did not start
  bool ok() const { return started && !timed_out && signal == 0 && exit_code == 0; }
};

// argv[0] is the program path (not searched in PATH; see find_program).
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s, const std::string& log_path);

// The first executable `name` in $PATH, or "" when there is none.
std::string find_program(const std::string& name);

// The last non-empty line of a text file (at most 300 bytes of it), or "".
std::string last_line_of(const std::string& path);

}  // namespace telenano::edge
