#pragma once
// What the CPU running us can do, for kernels compiled for more than the
// x86-64 baseline (each is chosen at run time and has a portable twin).
namespace macchia::geo {

// AVX2 (false on other architectures).
bool cpuHasAvx2();

} // namespace macchia::geo
