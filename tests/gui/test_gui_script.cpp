// The window's script language (app/gui/script.hpp): every `do` line is
// checked against the actions' table (app/gui/script_actions.hpp) when the
// script is read, numbers as strictly as the command line reads them, and a
// bad line is refused naming the file and its line.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "app/gui/script.hpp"
#include "app/gui/script_actions.hpp"
#include "physics/core/error.hpp"
#include "tests/common/file_error_of.hpp"

using namespace telenano;
using namespace telenano::app::gui;

namespace {

// The message parse_script refuses `text` with ("" when it takes it).
std::string refusal(const std::string& text) {
  try {
    parse_script(text, "s.txt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GuiScript, RefusesIssue13sCrashLinesWithTheirLineNumber) {
  struct Case {
    const char* line;
    const char* names;  // what the message must name
  };
  for (const Case& c : {Case{"do camera nan 40 1", "'nan' is not a finite number"},
                        Case{"do camera 30 40 0", "0 is outside [0.05, 500]"},
                        Case{"do camera 1e308 -1e308 1", "1e308 is outside [-360, 360]"},
                        Case{"do profile nan nan nan nan", "'nan' is not a finite number"}}) {
    SCOPED_TRACE(c.line);
    const std::string why = refusal(std::string("wait 0.1\n# a comment\n") + c.line + "\nquit\n");
    EXPECT_EQ(why.rfind("s.txt:3: ", 0), 0u) << why;  // the file and the line, first
    EXPECT_NE(why.find(c.names), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;  // one line
  }
}

TEST(GuiScript, NumbersAreReadAsStrictlyAsOnTheCommandLine) {
  // Trailing text, an empty number, hex, infinity and an out-of-range value
  // are refused (strtod took "1.5x" as 1.5 and "nan" as NaN); in range they pass.
  for (const char* bad : {"do finger 1.5x", "do finger inf", "do finger 0x10", "do finger 19", "do follow 0",
                          "do replay f.tnrec 1000", "do push speed -1", "do path 0.1 0.2 0.3 0.4 0.5",
                          "do path 0.1 0.2 1.3 0.4", "do camera 30 -90", "do mode pushy", "do controller lqr",
                          "do scenario touch-gold", "do set tip_radius_m", "do push source webcam",
                          "do push method magic", "do push run now", "do release 1", "do bogus"})
    EXPECT_NE(refusal(bad), "") << bad;
  for (const char* good : {"do finger 1.5", "do finger -0.25", "do follow 2e-6", "do replay f.tnrec 2",
                           "do push speed 0", "do path 0.12 0.35 0.62 0.35 0.62 0.65", "do camera 30",
                           "do camera -200 89.5 3", "do mode file-viewer", "do controller vi", "do scenario touch-mica",
                           "do set tip_radius_m=25e-9", "do push source camera:0", "do push method components",
                           "do push calibrate", "do profile 0.05 0.56 0.95 0.8", "do record", "do record stop",
                           "do params hide", "do param tip_radius_m 1"})
    EXPECT_EQ(refusal(good), "") << good;
}

TEST(GuiScript, UnknownActionsNameTheKnownOnes) {
  const std::string why = check_action("bogus", {});
  EXPECT_NE(why.find("unknown action 'bogus'"), std::string::npos) << why;
  for (const char* known : {"mode", "scenario", "finger", "push", "camera", "param"})
    EXPECT_NE(why.find(known), std::string::npos) << why;
  EXPECT_EQ(action_names().find("mode, scenario, finger"), 0u);
}

// --script FIFO blocked the window for ever; a folder or a device is
// refused for what it is too (issue 13), at once.
TEST(GuiScript, ReadsOnlyARegularFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("telenano-script-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir / "fifo.txt").c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(test_util::file_error_of([&] { read_script((dir / "fifo.txt").string()); }).find("is a FIFO"),
            std::string::npos);
  EXPECT_NE(test_util::file_error_of([&] { read_script(dir.string()); }).find("is a directory"), std::string::npos);
  EXPECT_NE(test_util::file_error_of([] { read_script("/dev/zero"); }).find("character device"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << "the reader waited on a FIFO";
  fs::remove_all(dir);
}
