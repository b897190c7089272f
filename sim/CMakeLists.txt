# The mechanical (and, later, chemical) simulator. Depends on nothing else of cytoquake.
add_library(cytoquake_sim
  param_spec.cpp
  params.cpp
  run_params.cpp
  network.cpp
  force_field.cpp
  far_pair_model.cpp
  minimizer.cpp
  network_builder.cpp
  filament_dynamics.cpp
  tensions.cpp
  mechanochemistry.cpp
  simulation.cpp
  curvature_preconditioner.cpp
  block_cholesky.cpp
  allocator.cpp
  terms/filament_stretching.cpp
  terms/filament_bending.cpp
  terms/linker_stretching.cpp
  terms/motor_stretching.cpp
  terms/excluded_volume.cpp
  terms/cylinder_pair_integral.cpp
  terms/boundary_repulsion.cpp
  chemistry/indexed_priority_queue.cpp
  chemistry/next_reaction.cpp
  chemistry/chemistry_params.cpp
  chemistry/rates.cpp
  chemistry/compartments.cpp
)
target_include_directories(cytoquake_sim PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_features(cytoquake_sim PUBLIC cxx_std_20)
target_link_libraries(cytoquake_sim PRIVATE Eigen3::Eigen)
