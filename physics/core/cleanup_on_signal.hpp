// Clean-up that must happen even when telenano is interrupted: while a
// helper program runs, SIGINT, SIGTERM, SIGHUP and SIGQUIT first kill the
// registered process groups and remove the registered files and folders
// (in reverse order of registration: files before their folder), then do
// what the signal would have done (the previous handler, or the default:
// telenano ends with that signal). Everything the handler does is
// async-signal-safe: kill, unlink, rmdir on fixed slots.
//
// The scoped registrations below add and remove themselves; normal exits
// and exceptions clean up through their owners' destructors as usual.
#pragma once

#include <sys/types.h>

#include <string>

#include "physics/core/no_copy.hpp"

namespace telenano::core {

// A process group to kill if telenano is stopped while it runs.
class ScopedProcessGroup : core::NoCopy {
 public:
  explicit ScopedProcessGroup(pid_t pgid);
  ~ScopedProcessGroup();

 private:
  int slot_;
};

// A file (or an empty folder, removed after its files) to delete if
// telenano is stopped while it exists.
class ScopedRemoval : core::NoCopy {
 public:
  explicit ScopedRemoval(const std::string& path);
  ~ScopedRemoval();

 private:
  int slot_;
};

}  // namespace telenano::core
