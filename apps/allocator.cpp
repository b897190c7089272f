#include "apps/allocator.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cytoquake::app {

namespace {
constexpr int kMmapThresholdBytes = 32 << 20;
constexpr int kTrimThresholdBytes = 128 << 20;
}  // namespace

void configure_allocator() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes);
#endif
}

}  // namespace cytoquake::app
