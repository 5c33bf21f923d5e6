#include "bispec/core/memory_reuse.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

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

#if defined(__linux__)
namespace {

// Bytes the kernel holds free in blocks of 2 MiB or more (/proc/buddyinfo: free blocks per zone by
// order, 4 KiB << order each; orders 9 and up), or 0 where that is not known.
std::size_t free_huge_page_bytes() {
  std::FILE* in = std::fopen("/proc/buddyinfo", "r");
  if (!in) return 0;
  std::size_t bytes = 0;
  char line[512];
  while (std::fgets(line, sizeof line, in)) {
    const char* zone = std::strstr(line, "zone");
    if (!zone) continue;
    const char* at = zone + 4;
    while (*at == ' ') ++at;
    while (*at && *at != ' ') ++at;  // the zone's name
    for (int order = 0;; ++order) {
      char* end = nullptr;
      const unsigned long long count = std::strtoull(at, &end, 10);
      if (end == at) break;
      if (order >= 9) bytes += static_cast<std::size_t>(count) << (order + 12);
      at = end;
    }
  }
  std::fclose(in);
  return bytes;
}

}  // namespace
#endif

bool populate_pages(void* p, std::size_t bytes) {
#if defined(__linux__)
  constexpr int kPopulateWrite = 23;  // MADV_POPULATE_WRITE (linux/mman.h), absent from older headers
  static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
  if (end <= begin) return true;
  // Huge pages for the 2 MiB-aligned interior where the system offers them on request (transparent
  // huge pages "madvise"): one fault and one TLB entry per 2 MiB instead of 512. Only when the kernel
  // holds twice that much free in 2 MiB blocks already: otherwise it would compact memory to make
  // them, which on a machine full of page cache can stall the call for seconds.
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto huge_begin = (begin + huge - 1) / huge * huge, huge_end = end / huge * huge;
  if (page == 4096 && huge_end > huge_begin && free_huge_page_bytes() >= 2 * (huge_end - huge_begin))
    madvise(reinterpret_cast<void*>(huge_begin), huge_end - huge_begin, MADV_HUGEPAGE);
  return madvise(reinterpret_cast<void*>(begin), end - begin, kPopulateWrite) == 0;
#else
  (void)p;
  (void)bytes;
  return false;
#endif
}

}  // namespace bispec
