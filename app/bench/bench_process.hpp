// What the benchmarks of whole commands need: run a program as a user would
// (no shell; stdin from /dev/null, stdout to a file or /dev/null), measure
// its wall and CPU time (wait4's rusage) and its peak memory, and find the
// telenano executables beside this one. Used by the start-up, convert and
// snapshot benchmarks, which time telenano against its anchors (Gwyddion,
// cp) in the same run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "physics/core/json.hpp"
#include "physics/core/no_copy.hpp"

namespace telenano::app {

struct ProcessRun {
  double wall_s = 0;   // start to exit
  double cpu_s = 0;    // user + system of the child
  int exit_code = -1;  // -1: it did not start or a signal ended it
};

// argv[0] is looked up in PATH when it has no '/'. `env` entries
// ("NAME=value") are added to this process's environment.
ProcessRun run_measured(const std::vector<std::string>& argv, const std::string& stdout_path = "/dev/null",
                        const std::vector<std::string>& env = {});

// Peak resident memory of one run (MB = 1e6 bytes), through GNU time
// (/usr/bin/time -f %M, Debian package time); NaN when it is not installed.
// Not from our own wait4: a child spawned from this process reports at
// least this process's peak (Linux keeps the larger of the two across exec).
double peak_memory_MB(const std::vector<std::string>& argv);

// build/bin/<name>: the folder of this executable (the telenano front and
// its siblings live together).
std::string sibling_path(const std::string& name);

// The first `name` in PATH, or "" (an anchor that is not installed).
std::string program_in_path(const std::string& name);

// Median, min and max of repeated runs, as JSON {PREFIX_ms_median, ...};
// also the CPU-time median, which other jobs on a shared machine disturb
// less than the wall clock.
struct RunSeries {
  std::vector<ProcessRun> runs;
  double wall_ms_median() const;
  double cpu_ms_median() const;
  void report(json::Value& out, const std::string& prefix) const;
};

// A fresh folder under the temp dir, removed with everything in it.
class ScratchDir : core::NoCopy {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  std::filesystem::path operator/(const std::string& file) const { return path_ / file; }

 private:
  std::filesystem::path path_;
};

}  // namespace telenano::app
