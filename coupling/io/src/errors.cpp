#include "io/errors.hpp"

#include <cstdio>

namespace io {

std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

CaseError::CaseError(const std::string& file, const std::string& pointer,
                     const std::string& message)
    : InputError(printable(file + ": " + (pointer.empty() ? std::string("/") : pointer) +
                                   ": " + message)),
      file_(file),
      pointer_(pointer),
      message_(message) {}

}  // namespace io
