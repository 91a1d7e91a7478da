// Numbers as messages show them.
#include "topology/base/error.h"

#include <iomanip>
#include <sstream>

namespace topovol {

std::string shortNumber(double x) {
  std::ostringstream out;
  out << std::setprecision(6) << x;
  return out.str();
}

}  // namespace topovol
