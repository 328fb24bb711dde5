// Error handling policy (after Drake):
//  - bad user input (files, command lines, messages) throws InputError whose message
//    names the file, the key, the value and what was expected;
//  - misuse of the API by a caller throws std::invalid_argument / std::logic_error;
//  - internal bugs hit COMMON_ASSERT, which aborts with file and line;
//  - expected numerical outcomes (trim not converged, ...) are returned as values.
// Libraries never catch their own exceptions.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace common {

/// Bad input from a user: a config file, a command line, a message, a table.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] inline void AssertionFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "internal error: assertion '%s' failed at %s:%d\n", condition, file,
               line);
  std::abort();
}
}  // namespace internal

}  // namespace common

/// Checks an internal invariant (a bug if false); always on, also in Release builds.
#define COMMON_ASSERT(condition)                                                    \
  do {                                                                           \
    if (!(condition)) ::common::internal::AssertionFailed(#condition, __FILE__, __LINE__); \
  } while (false)
