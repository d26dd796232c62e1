// Process-wide allocator policy for cfsnav's hot paths. glibc returns freed blocks of a few MB
// to the kernel (mmap for large blocks, heap trimming), so re-allocating activation, frame or
// sample buffers on every update / step costs a page fault per 4 KiB touched; measured here at
// 2x on the learner's update (docs/architecture.md, platform facts: up to 3.5x on rendering, 5x on DDS round trips).
// KeepFreedMemory() makes glibc keep and re-use freed memory instead. Call once from main(),
// before threads start.
#pragma once

#include <cstdint>

namespace cfsnav {

void KeepFreedMemory();

// Bytes of memory the kernel reports available now (MemAvailable), or -1 when unknown: what a
// process checks its planned buffers against before allocating them.
int64_t AvailableMemoryBytes();

}  // namespace cfsnav
