#pragma once
// The message of the InputError a call throws, for tests of error texts.
#include <functional>
#include <string>

#include "fzlmi/core/error.hpp"

namespace fzlmi::testing {

/// What `f` throws as InputError, or `none` when it returns (any other exception propagates,
/// so a crash of the wrong kind fails the test).
inline std::string InputErrorOf(const std::function<void()>& f, const std::string& none = "") {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return none;
}

}  // namespace fzlmi::testing
