#pragma once
#include <stdexcept>
#include <string>

namespace adit {

// Bad input from the user (scenario, vehicle, asset, flag): exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace adit
