#pragma once
/// @file
/// Writing a configuration back with some values replaced (e.g. `fzlmi design` writes the
/// input config with the chosen gains as design.yaml). The document is re-emitted by
/// yaml-cpp: every key and value is kept (comments are not), so the result reads exactly
/// as the input did apart from the replaced values. yaml-cpp stays out of this header.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// A matrix value at a key path ({"controller", "K"}), written as a list of rows.
struct ConfigMatrixValue {
  std::vector<std::string> path;
  Eigen::MatrixXd value;
};

/// The text of `file` with every value replaced (the path must exist: InputError
/// otherwise), preceded by `header` (each line written as a YAML comment). Numbers are
/// written with the fewest digits (at most 17) that read back exactly.
std::string ConfigWithValues(const std::string& file, const std::vector<ConfigMatrixValue>& values,
                             const std::string& header);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
