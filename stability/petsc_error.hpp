#pragma once
// PETSc/SLEPc error handling inside the stability module (internal header). Internal code returns
// PetscErrorCode and uses PetscCall/PetscCheck (PETSc style); the public entry points wrap
// those calls with `throw_on_error`, turning a PETSc error into a C++ exception.
#include <petscsys.h>

#include "stability/errors.hpp"

namespace cytoquake::stability {

/// Throws SolverError with PETSc's message when `ierr` is non-zero.
void throw_on_error(PetscErrorCode ierr, const char* what);

}  // namespace cytoquake::stability
