#include "core/allocator.h"

#include <cstdlib>  // (defines __GLIBC__ on glibc)
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pbgi {

void keep_freed_memory() {
#if defined(__GLIBC__)
  // Blocks up to 32 MiB (glibc's largest threshold on 64-bit) from the heap rather than from
  // their own mappings, which free() unmaps; and no trimming of the heap's top
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace pbgi
