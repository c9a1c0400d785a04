// The one way a class says it owns something that must not be duplicated
// (a file, a socket, a GL object, a child process, a thread): it derives
// from core::NoCopy, whose copy constructor and copy assignment are
// deleted, instead of deleting both in each class. Moving is left to the
// class: one that declares no move operations cannot be moved either (its
// destructor is user-declared), one that declares them moves as it says.
#pragma once

namespace telenano::core {

class NoCopy {
 protected:
  NoCopy() = default;
  ~NoCopy() = default;
  NoCopy(const NoCopy&) = delete;
  NoCopy& operator=(const NoCopy&) = delete;
  NoCopy(NoCopy&&) = default;
  NoCopy& operator=(NoCopy&&) = default;
};

}  // namespace telenano::core
