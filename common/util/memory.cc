#include "common/util/memory.h"

#include <fstream>
#include <string>

#include <malloc.h>

namespace cfsnav {

void KeepFreedMemory() {
  mallopt(M_MMAP_MAX, 0);         // every block from the heap, none mmap-ed per allocation
  mallopt(M_TRIM_THRESHOLD, -1);  // never shrink the heap back
}

int64_t AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemAvailable:", 0) == 0) return std::stoll(line.substr(13)) * 1024;  // "... kB"
  }
  return -1;
}

}  // namespace cfsnav
