#pragma once
// agrl::base: names and values as a person should see them in a message or
// a terminal. Every name agrl prints (file names, run names, keys, values
// echoed back) passes through Printable: control characters and bytes that
// are not UTF-8 become visible escapes (\n, \t, \x1b), so a hostile name can
// neither move the cursor nor forge a line, and a long value is cut with its
// length said.

#include <cstddef>
#include <string>
#include <string_view>

namespace agrl::base {

/// The length in bytes of the UTF-8 sequence at the start of `s`, or 0 when
/// it is not a well-formed sequence of a printable character (C1 controls,
/// overlong forms and surrogates are not).
inline size_t Utf8Length(std::string_view s) {
  const auto b = [&](size_t i) { return static_cast<unsigned char>(s[i]); };
  const auto cont = [&](size_t i) { return i < s.size() && (b(i) & 0xC0) == 0x80; };
  const unsigned char c = b(0);
  if (c < 0x80) return (c >= 0x20 && c != 0x7f) ? 1 : 0;
  if (c >= 0xC2 && c <= 0xDF && cont(1))
    return c == 0xC2 && b(1) < 0xA0 ? 0 : 2;  // C1: U+0080-009F
  if (c >= 0xE0 && c <= 0xEF && cont(1) && cont(2)) {
    if (c == 0xE0 && b(1) < 0xA0) return 0;   // overlong
    if (c == 0xED && b(1) >= 0xA0) return 0;  // surrogates
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4 && cont(1) && cont(2) && cont(3)) {
    if (c == 0xF0 && b(1) < 0x90) return 0;   // overlong
    if (c == 0xF4 && b(1) >= 0x90) return 0;  // above U+10FFFF
    return 4;
  }
  return 0;
}

/// True when `s` has a control character (any byte below 0x20, or DEL):
/// such a name is refused where it would be written into a script or a
/// line-based file.
inline bool HasControl(std::string_view s) {
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) return true;
  }
  return false;
}

/// `s` with control characters and malformed UTF-8 as escapes (\n, \r, \t,
/// \0, \xNN) and a backslash as itself; when the result would exceed `max`
/// bytes it is cut there, with "... (N bytes)" giving the whole length.
inline std::string Printable(std::string_view s, size_t max = 200) {
  static const char* hex = "0123456789abcdef";
  std::string o;
  size_t i = 0;
  for (; i < s.size() && o.size() < max;) {
    const size_t n = Utf8Length(s.substr(i));
    if (n > 0) {
      o.append(s.data() + i, n);
      i += n;
      continue;
    }
    const unsigned char c = static_cast<unsigned char>(s[i++]);
    switch (c) {
      case '\n':
        o += "\\n";
        break;
      case '\r':
        o += "\\r";
        break;
      case '\t':
        o += "\\t";
        break;
      case '\0':
        o += "\\0";
        break;
      default:
        o += "\\x";
        o += hex[c >> 4];
        o += hex[c & 15];
    }
  }
  if (i < s.size()) o += "... (" + std::to_string(s.size()) + " bytes)";
  return o;
}

}  // namespace agrl::base
