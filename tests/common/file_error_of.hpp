// What a call refuses: the message of the telenano::FileError it throws,
// "" when it throws none. Shared by the file tests (core, io, cli).
#pragma once

#include <functional>
#include <string>

#include "physics/core/error.hpp"

namespace telenano::test_util {

inline std::string file_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace telenano::test_util
