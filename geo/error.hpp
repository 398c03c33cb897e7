#pragma once
#include <stdexcept>
#include <string>

namespace macchia {

// Bad input or data (a file, a scene key, a value). The message names what was
// wrong and what was expected; main reports it once and exits 2.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace macchia
