// `telenano slave-serve` (or rig-sim) in a process of its own for the two-process link
// tests (tests/cli/test_link_cli.cpp, the app's tests/gui): its stdout on a
// pipe, read line by line with a timeout; killed (by its pid) on
// destruction if it is still running, so a failing test leaves no server.
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "physics/core/json.hpp"

namespace telenano::test_cli {

// `telenano slave-serve ARGS`, its stdout on a pipe; killed on destruction if still running.
class ServerProcess {
 public:
  explicit ServerProcess(const std::vector<std::string>& args) : ServerProcess("slave-serve", args) {}
  // `telenano COMMAND ARGS` (rig-sim: the Nanonis-protocol server).
  ServerProcess(const std::string& command, const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
      std::vector<std::string> all = {TELENANO_BINARY, command};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (auto& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(TELENANO_BINARY, argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    out_ = fds[0];
  }
  ~ServerProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) ::close(out_);
  }
  // The next line of its stdout, waiting at most `timeout_s` (empty: none).
  std::string line(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string l = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return l;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return {};
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, int(left.count())) <= 0) return {};
      char chunk[4096];
      const ssize_t n = ::read(out_, chunk, sizeof chunk);
      if (n <= 0) return {};
      buffer_.append(chunk, std::size_t(n));
    }
  }
  // Waits for it to exit by itself (true) within `timeout_s`.
  bool exits_within(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  int status() const { return status_; }
  bool started() const { return pid_ > 0 && out_ >= 0; }
  // Stops it now (SIGKILL: a controller that dies mid-session) and reaps it.
  void kill_now() {
    if (pid_ <= 0 || exited_) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    exited_ = true;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1, status_ = -1;
  bool exited_ = false;
  std::string buffer_;
};

// The listening line's port (0 when the line is not one).
inline int listening_port(const std::string& line) {
  if (line.empty()) return 0;
  const json::Value v = json::parse(line);
  const json::Value* port = v.find("tcp_port");
  return port && port->is_number() ? int(port->as_number()) : 0;
}

}  // namespace telenano::test_cli
