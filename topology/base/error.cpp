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

namespace {

// The length of the UTF-8 sequence at text[i], or 0 if none starts there.
size_t utf8Length(const std::string& text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const size_t n = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xe ? 3 : (lead >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((byte(i + k) >> 6) != 0x2) return 0;
  return n;
}

// `text` with control characters and bytes that are not UTF-8 written as \xHH (a file's bytes
// quoted in a message stay one printable line).
std::string printable(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t n = utf8Length(text, i);
    if (n == 0 || c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += {'\\', 'x', hex[c >> 4], hex[c & 15]};
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out;
}

}  // namespace

std::string shortMessage(const std::string& message) {
  std::string out;
  size_t i = 0;
  while (i < message.size()) {
    const bool blank = message[i] == ' ' || message[i] == '\n';
    size_t j = i;
    while (j < message.size() && (message[j] == ' ' || message[j] == '\n') == blank) ++j;
    out += blank ? std::string(j - i, ' ') : printable(shortText(message.substr(i, j - i)));
    i = j;
  }
  return out;
}

}  // namespace topovol
