#pragma once
// A number in messages and reports: `precision` significant digits in the shortest of fixed
// and scientific notation (std::ostream's default float format), "inf"/"-inf"/"nan" spelled
// out. One form for every module's messages, so a value reads the same everywhere.

#include <string>

namespace fzlmi::internal {

std::string NumberText(double v, int precision = 6);

}  // namespace fzlmi::internal
