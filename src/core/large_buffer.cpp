#include "core/large_buffer.h"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace charmix::detail {
namespace {

constexpr size_t kHuge = size_t(2) << 20;  // a transparent huge page (x86-64, arm64 4K)

size_t mappedSize(size_t bytes) {
  return (bytes + kHuge - 1) / kHuge * kHuge;
}

}  // namespace

void* allocateLarge(size_t bytes) {
  if (bytes == 0) return nullptr;
  if (bytes < kHuge) {
    void* p = std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  // Mapped one huge page over and trimmed to a huge-page boundary at both ends, so that
  // every 2 MiB of it can be one page.
  const size_t size = mappedSize(bytes);
  void* raw =
      ::mmap(nullptr, size + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (start + kHuge - 1) / kHuge * kHuge;
  if (aligned > start) ::munmap(raw, aligned - start);
  if (const size_t tail = start + kHuge - aligned)  // what the head trim left at the end
    ::munmap(reinterpret_cast<void*>(aligned + size), tail);
  // Advice only: where transparent huge pages are off it fails and 4 KiB pages serve.
  ::madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);
  return reinterpret_cast<void*>(aligned);
}

void freeLarge(void* p, size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kHuge) {
    std::free(p);
    return;
  }
  ::munmap(p, mappedSize(bytes));
}

}  // namespace charmix::detail
