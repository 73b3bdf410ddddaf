// The `sightline` executable's global operator new: large blocks are backed by transparent huge
// pages.
//
// Why: a small input's run is dominated by zero-filling a few large fixed buffers (assimp's OBJ
// reader alone fills two of 16 MiB for a 16-vertex file), and on a kernel whose huge pages are
// "madvise" only, every 4 KiB page of them is a separate fault. Asking for huge pages on a fresh
// block turns thousands of faults into a handful. The replacement lives in the executable, so it
// also serves the shared libraries (assimp, OpenVDB) that allocate with operator new; the
// library targets and the Python module keep the standard one. glibc's own switch for this
// (GLIBC_TUNABLES glibc.malloc.hugetlb=1) is read before main, too late for a process to set
// for itself; batch still sets it for its children (tools/child_process.cpp).
//
// Blocks come from malloc and go back to free, as with the standard operator new, so sized,
// array and nothrow forms (which libstdc++ routes through these two) keep working. Sanitizer
// builds keep their own allocator, which checks new/delete pairs.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Below a few huge pages the advice buys little and costs a system call.
constexpr std::size_t kAdviseFrom = 2 * kHugePage;

void advise_huge_pages(void* block, std::size_t size) noexcept {
  const auto begin = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + size) & ~(kHugePage - 1);
  if (last <= first) return;
  // Advice only: where the kernel has no huge pages to give, the block is served as before.
  (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

void* allocate(std::size_t size) {
  for (;;) {
    if (void* block = std::malloc(size == 0 ? 1 : size)) {
      if (size >= kAdviseFrom) advise_huge_pages(block, size);
      return block;
    }
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void operator delete(void* block) noexcept {
  std::free(block);
}
void operator delete[](void* block) noexcept {
  std::free(block);
}
void operator delete(void* block, std::size_t) noexcept {
  std::free(block);
}
void operator delete[](void* block, std::size_t) noexcept {
  std::free(block);
}

#endif
