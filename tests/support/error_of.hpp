#pragma once
// The bispec::Error a call throws, for looking at where it points; fails the test if it throws none.
#include <gtest/gtest.h>

#include "bispec/core/error.hpp"

namespace bispec::testing {

template <class F>
Error error_of(F&& call) {
  try {
    call();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no bispec::Error thrown";
  return Error("", "no error");
}

}  // namespace bispec::testing
