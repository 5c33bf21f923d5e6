#pragma once
// Numbers as text: exactly (settings and attributes that are read back) or short (messages, logs).
#include <charconv>
#include <cstdio>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace bispec {

// The shortest text that reads back as the same double (std::to_chars).
inline std::string exact_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(std::begin(buffer), std::end(buffer), value);
  return std::string(buffer, result.ptr);
}

// At most `digits` significant digits, like printf's %g.
inline std::string short_number(double value, int digits = 10) {
  std::ostringstream out;
  out.precision(digits);
  out << value;
  return out.str();
}

// "0", "1", "0.5": redshifts in file names (%g).
inline std::string redshift_label(double z) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", z);
  return text;
}

// The lines joined with '\n' (no trailing one), as multi-line attributes are stored.
inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += (text.empty() ? "" : "\n") + line;
  return text;
}

}  // namespace bispec
