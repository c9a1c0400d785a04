// Run the built telenano binary as a user would and capture what it says:
// stdout, stderr and the exit status. Shared by every CLI test (tests/app,
// tests/haptics, tests/render); TELENANO_BINARY comes from tests/CMakeLists.txt.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace telenano::test_cli {

struct Result {
  int status = -1;  // exit status; 128 + N when killed by signal N; -1 when it did not start
  std::string out, err;
};

// A whole file as bytes (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One word for sh, whatever it holds.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `command_line` with sh; its last command's stdout and stderr go to
// scratch files that are read back and removed.
inline Result run_shell(const std::string& command_line) {
  static int counter = 0;
  const std::string base = (std::filesystem::temp_directory_path() /
                            ("telenano-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                               .string();
  const std::string out_path = base + ".out", err_path = base + ".err";
  const int status =
      std::system((command_line + " >" + shell_quote(out_path) + " 2>" + shell_quote(err_path)).c_str());
  Result r;
  if (status != -1) r.status = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::error_code ec;
  std::filesystem::remove(out_path, ec);
  std::filesystem::remove(err_path, ec);
  return r;
}

// A fresh scratch folder NAME-PID under the temp dir (emptied if it exists):
// the pid keeps two suites running side by side on one machine apart.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// `telenano ARGS...`, every argument one word. `prefix` goes before the
// binary (e.g. "xvfb-run -a -s '...'"), `env` before that.
inline Result run(const std::vector<std::string>& args, const std::string& prefix = "", const std::string& env = "") {
  std::string cmd = env + " " + prefix + " " + shell_quote(TELENANO_BINARY);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  return run_shell(cmd);
}

// `telenano ARGS` with ARGS passed to sh as written.
inline Result run_line(const std::string& args) { return run_shell(shell_quote(TELENANO_BINARY) + " " + args); }

// A refusal: exit 2 and exactly one line on stderr that contains `needle`.
inline void expect_one_line_refusal(const Result& r, const std::string& args, const std::string& needle) {
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": '" << r.err << "' lacks '" << needle << "'";
}

// A fresh folder per test (telenano_SUITE_PID_TEST under the temp dir),
// removed afterwards; run() starts telenano in it.
class FolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("telenano_" + std::string(info->test_suite_name()) + "_" +
                                                     std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // `telenano ARGS` in the test's folder, ARGS passed to sh as written;
  // `env_` (e.g. "env -u DISPLAY") goes before the binary.
  Result run(const std::string& args) {
    return run_shell("cd " + shell_quote(dir_.string()) + " && " + env_ + " " + shell_quote(TELENANO_BINARY) + " " +
                     args);
  }
  // A refusal (see expect_one_line_refusal) that prints nothing on stdout.
  void expect_refused(const std::string& args, const std::string& needle) {
    const Result r = run(args);
    expect_one_line_refusal(r, args, needle);
    EXPECT_TRUE(r.out.empty()) << args;
  }

  std::filesystem::path dir_;
  std::string env_;
};

}  // namespace telenano::test_cli
