#pragma once
#include <functional>

namespace macchia {

// Reports a fraction in [0, 1] of a long step; an empty function is silent.
using ProgressFn = std::function<void(double fraction)>;

} // namespace macchia
