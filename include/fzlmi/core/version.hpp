#pragma once
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi {
/// The library's version, "MAJOR.MINOR.PATCH".
std::string Version();
}  // namespace fzlmi

FZLMI_PUBLIC_END
