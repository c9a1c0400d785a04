#include "app/bench/bench_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "app/bench/bench.hpp"
#include "physics/core/error.hpp"

extern char** environ;

namespace telenano::app {

ProcessRun run_measured(const std::vector<std::string>& argv, const std::string& stdout_path,
                        const std::vector<std::string>& env) {
  ProcessRun run;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const double t0 = now_s();
  const int err = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return run;
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  run.wall_s = now_s() - t0;
  run.cpu_s = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

double peak_memory_MB(const std::vector<std::string>& argv) {
  const std::string time = "/usr/bin/time";
  if (::access(time.c_str(), X_OK) != 0) return std::nan("");
  char tmpl[] = "/tmp/telenano-bench-time-XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) return std::nan("");
  ::close(fd);
  std::vector<std::string> wrapped = {time, "-f", "%M", "-o", tmpl};
  wrapped.insert(wrapped.end(), argv.begin(), argv.end());
  const ProcessRun run = run_measured(wrapped);
  std::ifstream in(tmpl);
  double kib = std::nan("");
  if (!(in >> kib) || run.exit_code != 0) kib = std::nan("");
  std::filesystem::remove(tmpl);
  return kib * 1024.0 / 1e6;  // %M is in KiB
}

std::string sibling_path(const std::string& name) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable's folder: " + ec.message());
  return (self.parent_path() / name).string();
}

std::string program_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

namespace {
double median_of(const std::vector<ProcessRun>& runs, double ProcessRun::*field) {
  std::vector<double> v;
  for (const auto& r : runs) v.push_back(r.*field);
  return percentiles(v).median;
}
}  // namespace

double RunSeries::wall_ms_median() const { return 1e3 * median_of(runs, &ProcessRun::wall_s); }
double RunSeries::cpu_ms_median() const { return 1e3 * median_of(runs, &ProcessRun::cpu_s); }

void RunSeries::report(json::Value& out, const std::string& prefix) const {
  std::vector<double> wall;
  bool all_ok = !runs.empty();
  for (const auto& r : runs) {
    wall.push_back(1e3 * r.wall_s);
    all_ok = all_ok && r.exit_code == 0;
  }
  const Percentiles p = percentiles(wall);
  out[prefix + "_ms_median"] = p.median;
  out[prefix + "_ms_min"] = p.min;
  out[prefix + "_ms_max"] = p.max;
  out[prefix + "_cpu_ms_median"] = cpu_ms_median();
  if (!all_ok) out[prefix + "_failed"] = true;
}

ScratchDir::ScratchDir(const std::string& name) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (name + "-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) throw FileError(tmpl, "cannot create a temporary folder");
  path_ = tmpl;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

PlainEnvironment::PlainEnvironment() {
  const char* value = std::getenv("GLIBC_TUNABLES");
  if (!value) return;
  had_ = true;
  saved_ = value;
  // The items of "a=1:b=2" but the hugetlb one.
  std::string kept;
  for (std::size_t at = 0; at <= saved_.size();) {
    std::size_t end = saved_.find(':', at);
    if (end == std::string::npos) end = saved_.size();
    const std::string item = saved_.substr(at, end - at);
    if (!item.empty() && item.rfind("glibc.malloc.hugetlb=", 0) != 0) kept += (kept.empty() ? "" : ":") + item;
    at = end + 1;
  }
  if (kept.empty()) ::unsetenv("GLIBC_TUNABLES");
  else ::setenv("GLIBC_TUNABLES", kept.c_str(), 1);
}

PlainEnvironment::~PlainEnvironment() {
  if (had_) ::setenv("GLIBC_TUNABLES", saved_.c_str(), 1);
}

}  // namespace telenano::app
