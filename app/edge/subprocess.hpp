// Running a helper program (Gwyddion) without a shell, fenced in:
//   - argv as given, stdin from /dev/null, stdout and stderr into a log file;
//   - its own process group, killed whole (SIGKILL) after the wall-clock
//     timeout, after it exits (any children it left), and when telenano
//     itself is stopped by SIGINT/SIGTERM/SIGHUP/SIGQUIT (cleanup_on_signal);
//     the kernel kills it too if telenano dies by SIGKILL (PR_SET_PDEATHSIG);
//   - resource limits set in the child before exec: CPU time, address space
//     (memory), the size of any file it writes (its temporary output), no
//     core dumps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace telenano::edge {

struct ProcessLimits {
  double cpu_s = 0;                    // RLIMIT_CPU; 0: none
  std::uint64_t address_space_bytes = 0;  // RLIMIT_AS; 0: none
  std::uint64_t file_bytes = 0;        // RLIMIT_FSIZE; 0: none
};

struct ProcessResult {
  bool started = false;    // false: the program could not be run at all
  bool timed_out = false;  // killed after the timeout
  int exit_code = -1;      // when it exited normally
  int signal = 0;          // when a signal ended it (SIGXCPU: CPU limit, SIGXFSZ: file-size limit)
  std::string error;       // why it did not start
  bool ok() const { return started && !timed_out && signal == 0 && exit_code == 0; }
};

// argv[0] is the program path (not searched in PATH; see find_program).
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s, const std::string& log_path,
                          const ProcessLimits& limits = {});

// The first executable `name` in $PATH, or "" when there is none.
std::string find_program(const std::string& name);

// The last non-empty line of a text file (at most 300 bytes of it), or "".
std::string last_line_of(const std::string& path);

// The lines of a small text file (a log), at most `max_bytes` of it.
std::vector<std::string> lines_of(const std::string& path, std::size_t max_bytes = 1 << 16);

}  // namespace telenano::edge
