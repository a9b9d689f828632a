#pragma once
#include <cstdio>
#include <string>

namespace fleetmap {

/// `v` with `digits` decimals, as messages and CSV files print numbers.
inline std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// `in` safe as XML or HTML text and attribute values.
inline std::string XmlEscape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// `in` as a message can show it: control bytes and bytes that are not
/// UTF-8 as \xNN, and cut after `max_chars` bytes with the length said, so
/// that a hostile name cannot flood or garble the terminal.
inline std::string Printable(const std::string& in, size_t max_chars = 64) {
  std::string out;
  for (size_t i = 0; i < in.size() && i < max_chars;) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    bool utf8 = extra >= 0 && i + extra < in.size();
    for (int k = 1; utf8 && k <= extra; ++k) {
      utf8 = (static_cast<unsigned char>(in[i + k]) >> 6) == 0x2;
    }
    if (c < 0x20 || c == 0x7f || !utf8) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
      ++i;
      continue;
    }
    out.append(in, i, 1 + extra);
    i += 1 + extra;
  }
  if (in.size() > max_chars) out += "... (" + std::to_string(in.size()) + " bytes)";
  return out;
}

}  // namespace fleetmap
