#pragma once
// Process-wide allocator settings for long simulations.
//
// Every cycle builds a new force field, a preconditioner (about 100,000 matrix entries and
// a sparse factor of ~1 MB) and the NMIIA site-pair lists, then frees them. With glibc's
// defaults, blocks of that size are mmap'ed and returned to the system at every free, so
// each cycle faults the same pages in again: on the C33 benchmark state 33,000 page faults
// and 12% of the CPU time (docs/performance.md). Keeping them in the heap (mmap only from
// 32 MB, trim only beyond 128 MB free) reuses the pages; the peak resident size is
// unchanged, since it is set by what is live at once.
namespace cytoquake::app {

/// Applies the settings above (glibc; a no-op elsewhere). Call once, early in main.
void configure_allocator();

}  // namespace cytoquake::app
