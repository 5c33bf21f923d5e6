#pragma once
// Freed memory kept in the process for later allocations (see docs/performance.md).
//
// First-touch page faults cost 1–2 GB/s per rank on some machines (virtual machines whose host backs
// guest memory lazily): a cold 256^3 run spent 37% of its time zeroing fresh pages. With glibc's
// defaults every large field is its own mmap and goes back to the system when freed, so the
// triangle counts' second-stage fields, the shell fields after the counts and every member of a
// suite fault in new pages again. Keeping freed memory lets them reuse pages already faulted in;
// the peak is unchanged (the memory is reused, not added).
#include <cstddef>
#include <vector>

namespace bispec {

// Call once, first thing in main: large allocations come from the heap (no mmap'd chunks) and the
// heap is never trimmed. A no-op outside glibc.
void keep_freed_memory_for_reuse();

// Asks the kernel to map every whole page of [p, p + bytes) now, in one call (Linux's
// MADV_POPULATE_WRITE, 5.14+), instead of one page fault per 4 KiB page on first touch: 900 MB of
// fresh memory took 0.29 s this way against 0.49 s touched page by page on this machine. Pages
// already mapped are left as they are (the contents are unchanged). The 2 MiB-aligned interior is
// first marked for transparent huge pages (MADV_HUGEPAGE), which systems set to "madvise" give only
// on request, as Gadget-4's HUGEPAGES option asks for them: one fault and one TLB entry per 2 MiB
// instead of 512 (docs/performance.md: a warm 256^3 run 2.1 -> 1.5 s). Best effort: returns false,
// having done nothing, where the call is unknown or refused (the pages then fault in on first touch as
// usual); where huge pages are off or none is free, the kernel gives ordinary pages.
bool populate_pages(void* p, std::size_t bytes);

// v.resize(size), with the pages of the added elements populated first (populate_pages) rather
// than faulted in one by one as the resize writes them; capacity beyond `size` stays untouched.
template <class T>
void resize_populated(std::vector<T>& v, std::size_t size) {
  if (v.capacity() < size) v.reserve(size);
  if (size > v.size()) populate_pages(v.data() + v.size(), sizeof(T) * (size - v.size()));
  v.resize(size);
}

}  // namespace bispec
