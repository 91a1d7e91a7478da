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

std::string shortText(const std::string& text) {
  constexpr size_t kMost = 200, kHead = 120, kTail = 60;
  if (text.size() <= kMost) return text;
  return text.substr(0, kHead) + "...(" + std::to_string(text.size() - kHead - kTail) + " characters)..." +
         text.substr(text.size() - kTail);
}

std::string shortMessage(const std::string& message) {
  std::string out;
  size_t i = 0;
  while (i < message.size()) {
    const bool blank = message[i] == ' ' || message[i] == '\n';
    size_t j = i;
    while (j < message.size() && (message[j] == ' ' || message[j] == '\n') == blank) ++j;
    out += blank ? message.substr(i, j - i) : shortText(message.substr(i, j - i));
    i = j;
  }
  return out;
}

}  // namespace topovol
