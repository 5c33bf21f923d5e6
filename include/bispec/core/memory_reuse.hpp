#pragma once
// Freed memory kept in the process for later allocations (issue 6, docs/performance.md).
//
// First-touch page faults cost 1–2 GB/s per rank on some machines (virtual machines whose host backs
// guest memory lazily): a cold 256^3 run spent 37% of its time zeroing fresh pages. With glibc's
// defaults every large field is its own mmap and goes back to the system when freed, so the
// triangle counts' second-stage fields, the shell fields after the counts and every member of a
// suite fault in new pages again. Keeping freed memory lets them reuse pages already faulted in;
// the peak is unchanged (the memory is reused, not added).
namespace bispec {

// Call once, first thing in main: large allocations come from the heap (no mmap'd chunks) and the
// heap is never trimmed. A no-op outside glibc.
void keep_freed_memory_for_reuse();

}  // namespace bispec
