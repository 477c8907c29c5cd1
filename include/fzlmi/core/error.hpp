#pragma once
/// @file
/// The two kinds of failure a call can report, kept apart from the outcome of a
/// solve (which is a status in the result, as OSQP does).

#include <stdexcept>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi {

/// Bad input: a config, a file, a flag or an argument that is malformed or out of
/// range. The message is one line that names what is wrong and where
/// ("data/x.yaml:12:5: key 'robot.masses': ..."). The command line maps it to exit 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A computation that could not be carried out (a factorisation that broke down,
/// a result that is not finite). The command line maps it to exit 3.
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace fzlmi

FZLMI_PUBLIC_END
