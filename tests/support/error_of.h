// Test helper: runs f, expects it to throw common::InputError, returns the message (so tests can
// check what the user is told).
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"

namespace hfm::testing {

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const common::InputError& e) {
    return e.what();
  }
  FAIL("expected common::InputError");
  return {};
}

}  // namespace hfm::testing
