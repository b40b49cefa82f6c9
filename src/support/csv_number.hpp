// Numbers in the CSV files: the shortest text that reads back as the same
// double (std::to_chars), which is exact like 17 significant digits and about
// ten times cheaper than formatting through a stream (that formatting was most
// of the cost of writing Figure 3).
#pragma once

#include <charconv>
#include <ostream>

namespace frictionlab {

inline void put_number(std::ostream& out, double value) {
  char text[32];
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, value);
  out.write(text, r.ptr - text);
}

}  // namespace frictionlab
