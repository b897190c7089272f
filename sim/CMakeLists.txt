# The mechanochemical simulator. Depends on nothing else of cytoquake; its folders are
# layered (docs/architecture.md): core <- mechanics <- minimize <- chemistry <- run.
add_library(cytoquake_sim
  core/param_spec.cpp
  core/mechanics_params.cpp
  core/segment_distance.cpp
  core/cell_list.cpp
  core/network.cpp
  core/network_builder.cpp
  core/tensions.cpp
  mechanics/force_field.cpp
  mechanics/cylinder_neighbor_list.cpp
  mechanics/terms/filament_stretching.cpp
  mechanics/terms/filament_bending.cpp
  mechanics/terms/linker_stretching.cpp
  mechanics/terms/motor_stretching.cpp
  mechanics/terms/excluded_volume.cpp
  mechanics/terms/cylinder_pair_integral.cpp
  mechanics/terms/boundary_repulsion.cpp
  minimize/minimizer_params.cpp
  minimize/minimizer.cpp
  minimize/energy_minimizer.cpp
  minimize/far_pair_model.cpp
  minimize/curvature_preconditioner.cpp
  minimize/block_cholesky.cpp
  chemistry/indexed_priority_queue.cpp
  chemistry/next_reaction.cpp
  chemistry/chemistry_params.cpp
  chemistry/rates.cpp
  chemistry/compartments.cpp
  chemistry/uniform_index.cpp
  chemistry/binding_site_pairs.cpp
  chemistry/filament_dynamics.cpp
  chemistry/mechanochemistry.cpp
  run/run_params.cpp
  run/simulation.cpp
  run/memory_estimate.cpp
)
target_include_directories(cytoquake_sim PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_features(cytoquake_sim PUBLIC cxx_std_20)
# No errno from the math functions (nothing here reads it): sqrt is then one instruction
# without a check and a call for negative input, and loops with it vectorise. The values are
# the same to the bit (ctest reference); 1.3% fewer instructions per C33 cycle.
target_compile_options(cytoquake_sim PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
# GSL: the Gauss-Legendre nodes of the excluded volume's tensor rule.
target_link_libraries(cytoquake_sim PRIVATE Eigen3::Eigen PkgConfig::GSL)
