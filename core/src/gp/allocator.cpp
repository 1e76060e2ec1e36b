#include "auf/core/gp/allocator.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace auf::gp {

void KeepLargeBuffersOnHeap() {
#if defined(__GLIBC__)
  constexpr int kMmapThresholdBytes = 256 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, 2 * kMmapThresholdBytes);
#endif
}

}  // namespace auf::gp
