#include "common/util/memory.h"

#include <malloc.h>

namespace cfsnav {

void KeepFreedMemory() {
  mallopt(M_MMAP_MAX, 0);         // every block from the heap, none mmap-ed per allocation
  mallopt(M_TRIM_THRESHOLD, -1);  // never shrink the heap back
}

}  // namespace cfsnav
