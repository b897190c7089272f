#include "stability/blas_threads.hpp"

#include <cstdlib>

// OpenBLAS's own interface (cblas.h declares them too, with the whole of CBLAS).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
}

namespace cytoquake::stability {

int use_reproducible_blas_threads() {
  const bool user_set = std::getenv("OPENBLAS_NUM_THREADS") != nullptr || std::getenv("GOTO_NUM_THREADS") != nullptr ||
                        std::getenv("OMP_NUM_THREADS") != nullptr;
  if (!user_set) openblas_set_num_threads(1);
  return openblas_get_num_threads();
}

int blas_threads() { return openblas_get_num_threads(); }

}  // namespace cytoquake::stability
