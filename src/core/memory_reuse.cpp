#include "bispec/core/memory_reuse.hpp"

#include <cstdint>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace bispec {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);        // no allocation gets its own mmap, so none is unmapped when freed
  mallopt(M_TRIM_THRESHOLD, -1);  // never give the heap's top back (man mallopt: -1 disables trimming)
#endif
}

bool populate_pages(void* p, std::size_t bytes) {
#if defined(__linux__)
  constexpr int kPopulateWrite = 23;  // MADV_POPULATE_WRITE (linux/mman.h), absent from older headers
  static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
  if (end <= begin) return true;
  // Huge pages for the 2 MiB-aligned interior where the system offers them on request (transparent
  // huge pages "madvise"): one fault and one TLB entry per 2 MiB instead of 512.
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto huge_begin = (begin + huge - 1) / huge * huge, huge_end = end / huge * huge;
  if (huge_end > huge_begin) madvise(reinterpret_cast<void*>(huge_begin), huge_end - huge_begin, MADV_HUGEPAGE);
  return madvise(reinterpret_cast<void*>(begin), end - begin, kPopulateWrite) == 0;
#else
  (void)p;
  (void)bytes;
  return false;
#endif
}

}  // namespace bispec
