#pragma once
// Large scatter buffers (hundreds of MB) touch one page at a time; on a VM each
// 4 KB page fault is slow. Asking for transparent huge pages before the first
// touch makes that 512 times fewer faults. Only a hint: results never change.
#include <cstdint>
#include <sys/mman.h>
#include <vector>

namespace macchia::scatter {

inline void adviseHugePages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = 2u << 20;
  if (bytes < 4 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// v = n copies of fill, with the huge-page hint given before the pages are touched.
template <class T> void assignLarge(std::vector<T>& v, std::size_t n, const T& fill) {
  v.clear();
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
  v.assign(n, fill);
}

} // namespace macchia::scatter
