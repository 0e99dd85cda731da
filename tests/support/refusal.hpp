#pragma once
// The message of the InputError a callable throws; the test fails when it throws none.
#include <gtest/gtest.h>

#include <string>

#include "autonomy/def_check.hpp"  // InputError

namespace adit::test {

template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

}  // namespace adit::test
