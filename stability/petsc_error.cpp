#include "stability/petsc_error.hpp"

#include <string>

namespace cytoquake::stability {

void throw_on_error(PetscErrorCode ierr, const char* what) {
  if (ierr == 0) return;
  const char* text = nullptr;
  char* specific = nullptr;
  PetscErrorMessage(ierr, &text, &specific);
  std::string detail = text ? std::string(" (") + text : std::string();
  if (specific && *specific) detail += (detail.empty() ? " (" : ": ") + std::string(specific);
  if (!detail.empty()) detail += ")";
  throw SolverError(std::string(what) + ": PETSc error " + std::to_string(static_cast<int>(ierr)) + detail);
}

}  // namespace cytoquake::stability
