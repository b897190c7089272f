#include "stability/petsc_error.hpp"

#include <string>

namespace cytoquake::stability {

void throw_on_error(PetscErrorCode ierr, const char* what) {
  if (ierr == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(ierr, &text, nullptr);
  throw SolverError(std::string(what) + ": PETSc error " + std::to_string(static_cast<int>(ierr)) +
                    (text ? std::string(" (") + text + ")" : std::string()));
}

}  // namespace cytoquake::stability
