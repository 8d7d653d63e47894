#pragma once
// Storage for the per-mode arrays that every pass streams.
//
// Why not plain std::vector: its memory is 16-byte aligned, so every 64-byte (8-lane) load of
// the fused pass straddles two cache lines; and a large array sits on 4 KiB pages, so a pass
// over 10^6 modes (72 MB) walks ~18000 pages per impact through the TLB. Here arrays start on
// a 64-byte boundary, and arrays of 2 MiB and more start on a 2 MiB boundary with
// madvise(MADV_HUGEPAGE), which lets the kernel back them with huge pages where transparent
// huge pages are set to "madvise" (Debian's default); elsewhere the advice is simply ignored.
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace restitution::engine {

template <class T>
struct AlignedAllocator {
  using value_type = T;
  static constexpr std::size_t line = 64, huge_page = std::size_t{2} << 20;

  AlignedAllocator() noexcept = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    if (count > static_cast<std::size_t>(-1) / sizeof(T) - huge_page) throw std::bad_alloc();
    std::size_t bytes = count * sizeof(T);
    const std::size_t align = bytes >= huge_page ? huge_page : line;
    bytes = (bytes + align - 1) / align * align;  // aligned_alloc wants a multiple of align
    void* p = std::aligned_alloc(align, bytes);
    if (p == nullptr) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    if (align == huge_page) madvise(p, bytes, MADV_HUGEPAGE);  // advice only: errors ignored
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept {
    std::free(p);
  }

  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using aligned_vector = std::vector<T, AlignedAllocator<T>>;

}  // namespace restitution::engine
