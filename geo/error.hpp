#pragma once
#include <cstdio>
#include <stdexcept>
#include <string>

namespace macchia {

// Bad input or data (a file, a scene key, a value). The message names what was
// wrong and what was expected; main reports it once and exits 2.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// An output that could not be written (a full disk, an unwritable folder): not
// bad input. The message names the path and the OS error; main exits 3.
class OutputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A number as messages show it ("%g": 12, 0.5, 1e+30, nan, inf).
inline std::string shownNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

} // namespace macchia
