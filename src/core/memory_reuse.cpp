#include "bispec/core/memory_reuse.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace bispec {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);        // no allocation gets its own mmap, so none is unmapped when freed
  mallopt(M_TRIM_THRESHOLD, -1);  // never give the heap's top back (man mallopt: -1 disables trimming)
#endif
}

}  // namespace bispec
