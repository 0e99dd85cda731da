#pragma once
// The errors a command ends with, by exit code. InputError (bad input: 2) lives in the
// interface, so the onboard Defs' validate() throws the same type.
#include <cstring>
#include <stdexcept>
#include <string>

#include "autonomy/def_check.hpp"

namespace adit {

// The exit code of a command stopped because the OS refused a read or a write (disk full,
// quota, file size limit, permissions): not bad input (2), not an internal error (3).
inline constexpr int kExitIo = 4;

// The OS refused a read or a write; the message names the file and the OS's reason.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "cannot write runs/x/summary.json: No space left on device".
[[noreturn]] inline void throwIo(const std::string& what, const std::string& path, int err) {
  throw IoError(what + " " + path + ": " + std::strerror(err));
}

}  // namespace adit
