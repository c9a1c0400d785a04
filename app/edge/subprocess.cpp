#include "app/edge/subprocess.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "physics/core/cleanup_on_signal.hpp"

extern char** environ;

namespace telenano::edge {

namespace {

// What the child does between fork and exec: async-signal-safe calls only
// (the parent may have threads), everything prepared beforehand.
struct ChildPlan {
  char* const* argv;
  int log_fd, null_fd, report_fd;  // report_fd: CLOEXEC pipe that carries exec's errno
  pid_t parent;
  rlimit cpu, as, fsize, core;
  bool set_cpu, set_as, set_fsize;
};

[[noreturn]] void child_main(const ChildPlan& p) {
  ::setpgid(0, 0);
  // Dies with telenano, even when telenano dies by SIGKILL.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != p.parent) ::_exit(127);
  if (p.set_cpu) ::setrlimit(RLIMIT_CPU, &p.cpu);
  if (p.set_as) ::setrlimit(RLIMIT_AS, &p.as);
  if (p.set_fsize) ::setrlimit(RLIMIT_FSIZE, &p.fsize);
  ::setrlimit(RLIMIT_CORE, &p.core);
  // Dispositions and mask from a clean slate: telenano ignores SIGXFSZ
  // (a failed write is an error for it); the helper should die by it.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  for (int s : {SIGXFSZ, SIGXCPU, SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT}) ::sigaction(s, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::dup2(p.null_fd, STDIN_FILENO);
  ::dup2(p.log_fd, STDOUT_FILENO);
  ::dup2(p.log_fd, STDERR_FILENO);
  ::execve(p.argv[0], p.argv, environ);
  const int err = errno;
  ssize_t ignored = ::write(p.report_fd, &err, sizeof err);
  (void)ignored;
  ::_exit(127);
}

rlimit limit_of(std::uint64_t v) { return rlimit{rlim_t(v), rlim_t(v)}; }

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s, const std::string& log_path,
                          const ProcessLimits& limits) {
  ProcessResult result;
  if (argv.empty()) {
    result.error = "no program given";
    return result;
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int report[2] = {-1, -1};
  if (log_fd < 0 || null_fd < 0 || ::pipe2(report, O_CLOEXEC) != 0) {
    result.error = std::string("cannot prepare its log: ") + std::strerror(errno);
    for (int fd : {log_fd, null_fd, report[0], report[1]})
      if (fd >= 0) ::close(fd);
    return result;
  }
  ChildPlan plan{};
  plan.argv = args.data();
  plan.log_fd = log_fd;
  plan.null_fd = null_fd;
  plan.report_fd = report[1];
  plan.parent = ::getpid();
  // CPU seconds: the soft limit sends SIGXCPU, the hard one a second later SIGKILL.
  const auto cpu_s = std::uint64_t(std::ceil(limits.cpu_s));
  plan.cpu = rlimit{rlim_t(cpu_s), rlim_t(cpu_s + 1)};
  plan.as = limit_of(limits.address_space_bytes);
  plan.fsize = limit_of(limits.file_bytes);
  plan.core = rlimit{0, 0};
  plan.set_cpu = limits.cpu_s > 0;
  plan.set_as = limits.address_space_bytes > 0;
  plan.set_fsize = limits.file_bytes > 0;

  const pid_t pid = ::fork();
  if (pid == 0) child_main(plan);
  ::close(log_fd);
  ::close(null_fd);
  ::close(report[1]);
  if (pid < 0) {
    ::close(report[0]);
    result.error = std::string("fork: ") + std::strerror(errno);
    return result;
  }
  ::setpgid(pid, pid);  // also from here, so the group exists before we may kill it
  const core::ScopedProcessGroup guard(pid);
  int exec_errno = 0;
  ssize_t n = 0;
  do {
    n = ::read(report[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  int status = 0;
  if (n == ssize_t(sizeof exec_errno)) {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.error = std::strerror(exec_errno);
    return result;
  }
  result.started = true;

  // Poll for the exit, with a short sleep, until the deadline.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      ::kill(-pid, SIGKILL);
      result.error = std::string("waitpid: ") + std::strerror(errno);
      result.started = false;
      return result;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      result.timed_out = true;
      return result;
    }
    const timespec pause{0, 5'000'000};  // 5 ms
    ::nanosleep(&pause, nullptr);
  }
  ::kill(-pid, SIGKILL);  // anything it started and left behind in its group
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env ? path_env : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

std::vector<std::string> lines_of(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  std::string line;
  std::size_t total = 0;
  while (total < max_bytes && std::getline(in, line)) {
    total += line.size() + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::string last_line_of(const std::string& path) {
  std::string last;
  for (const auto& line : lines_of(path))
    if (!line.empty()) last = line;
  if (last.size() > 300) last = last.substr(0, 300) + "...";
  return last;
}

}  // namespace telenano::edge
