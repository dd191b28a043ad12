#pragma once
// Large arrays read at scattered indices (the DEM's per-disk records of a million disks) miss
// the TLB on every access with 4 KiB pages.  Linux backs memory advised with MADV_HUGEPAGE by
// 2 MiB pages ("transparent huge pages"; Debian's default mode is "madvise", so nothing is
// backed by them unless asked).  Measured on the paper's gas at N = 1e6: 6-8 % faster steps.
// A hint only: where the kernel declines, or off Linux, the memory is ordinary.
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gs::core {

// Below this size the arrays sit in cache anyway.
inline constexpr std::size_t kHugePageMinBytes = std::size_t{8} << 20;

// Gives v capacity for at least n elements (keeping its contents), in fresh memory advised
// for huge pages before it is first touched when that is at least kHugePageMinBytes.
// Call before the resize or assign that fills v.
template <class T>
void reserve_huge_pages(std::vector<T>& v, std::size_t n) {
    if (v.capacity() >= n) return;
    std::vector<T> fresh;
    fresh.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kHugePageMinBytes) {
        constexpr std::uintptr_t page = std::uintptr_t{2} << 20;
        const auto begin = reinterpret_cast<std::uintptr_t>(fresh.data());
        const std::uintptr_t first = (begin + page - 1) & ~(page - 1);
        const std::uintptr_t last = (begin + bytes) & ~(page - 1);
        if (last > first)
            madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE); // a hint
    }
#endif
    fresh.insert(fresh.end(), v.begin(), v.end());
    v.swap(fresh);
}

} // namespace gs::core
