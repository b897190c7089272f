#pragma once
// The number of OpenBLAS threads LAPACK runs with. Threaded reductions in the dense
// eigensolvers (dsytrd, dsyevd) round differently with another number of threads, which moves
// the last bits of eigenvalues and turns eigenvectors within near-degenerate subspaces; so
// results would depend on the machine's cores and on how many MPI processes share them. One
// thread by default makes them depend on neither; OPENBLAS_NUM_THREADS (or OMP_NUM_THREADS)
// set by the user wins (docs/stability.md, "Threads and reproducibility").
namespace cytoquake::stability {

/// Sets OpenBLAS to one thread unless the environment names a number; returns the number in
/// effect.
int use_reproducible_blas_threads();

/// OpenBLAS's current number of threads.
int blas_threads();

}  // namespace cytoquake::stability
