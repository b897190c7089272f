#pragma once
// Exceptions thrown at the stability module's public edge (no PETSc types here).
#include <stdexcept>

namespace cytoquake::stability {

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cytoquake::stability
