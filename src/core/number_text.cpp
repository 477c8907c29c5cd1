#include "core/number_text.hpp"

#include <sstream>

namespace fzlmi::internal {

std::string NumberText(double v, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace fzlmi::internal
