#pragma once
#include <array>
#include <cstdint>

// The AVX2 row kernel of Classifier::classifyInto, apart so that only these
// functions are compiled for AVX2 (the rest of the library runs on any x86-64).
namespace macchia::classify::detail {

// Classifies the first pixels of one row of `width` packed RGB pixels, each
// channel first reduced by `subtract` (saturating at 0), through the
// Classifier's two tables; writes their classes to `out` and returns how many
// it did: a multiple of 8 that leaves at least 2 pixels of the row for the
// caller (a block's loads read 4 bytes past its 24). Needs geo::cpuHasAvx2();
// on other architectures it does none.
int classifyRowAvx2(const std::uint8_t* rgb, int width, std::array<std::uint8_t, 3> subtract,
                    const std::uint16_t* top, const std::uint8_t* leaves, std::uint8_t* out);

} // namespace macchia::classify::detail
