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

/// `in` as one CSV field (RFC 4180): quoted, with its quotes doubled, when
/// it holds a comma, a quote or a line break; as it is otherwise.
inline std::string CsvField(const std::string& in) {
  if (in.find_first_of(",\"\r\n") == std::string::npos) return in;
  std::string out = "\"";
  for (char c : in) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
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

/// Length in bytes of the UTF-8 sequence that starts at `in[i]`, or 0 when
/// the bytes there are not UTF-8 (a stray continuation byte, a sequence cut
/// short).
inline int Utf8Length(const std::string& in, size_t i) {
  const unsigned char c = static_cast<unsigned char>(in[i]);
  const int n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
  for (int k = 1; k < n; ++k) {
    if (i + k >= in.size() || (static_cast<unsigned char>(in[i + k]) >> 6) != 0x2) return 0;
  }
  return n;
}

/// `in` as a message can show it: control bytes and bytes that are not
/// UTF-8 as \xNN, and cut after `max_chars` bytes with the length said, so
/// that a hostile name cannot flood or garble the terminal.
inline std::string Printable(const std::string& in, size_t max_chars = 64) {
  std::string out;
  for (size_t i = 0; i < in.size() && i < max_chars;) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    const int n = Utf8Length(in, i);
    if (c < 0x20 || c == 0x7f || n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
      ++i;
      continue;
    }
    out.append(in, i, n);
    i += n;
  }
  if (in.size() > max_chars) out += "... (" + std::to_string(in.size()) + " bytes)";
  return out;
}

}  // namespace fleetmap
