# The stability module: Hessians and spectra through PETSc/SLEPc. It may use the
# force-field interface of sim (sim/mechanics/force_field.hpp, sim/mechanics/force_term.hpp), never its
# chemistry; PETSc types stay in this directory's sources and in petsc_error.hpp.
add_library(cytoquake_stability
  petsc_error.cpp
  slepc_session.cpp
  blas_threads.cpp
  symmetric_eigen.cpp
  process_share.cpp
  hessian.cpp
  modes.cpp
  measures.cpp
  spacings.cpp
  projection.cpp
  analysis.cpp
  crosscheck.cpp
)
target_link_libraries(cytoquake_stability PUBLIC cytoquake_sim PRIVATE PkgConfig::SLEPC PkgConfig::PETSC PkgConfig::OPENBLAS MPI::MPI_CXX)
