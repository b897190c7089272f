include(GoogleTest)

add_library(cytoquake_test_support INTERFACE)
target_include_directories(cytoquake_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cytoquake_test_support INTERFACE
  CYTOQUAKE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  CYTOQUAKE_BINARY="$<TARGET_FILE:cytoquake>")

function(cytoquake_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} cytoquake_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

cytoquake_test(test_params cytoquake_sim)
cytoquake_test(test_terms cytoquake_sim Eigen3::Eigen)
cytoquake_test(test_block_cholesky cytoquake_sim Eigen3::Eigen)
cytoquake_test(test_excluded_volume cytoquake_sim)
cytoquake_test(test_force_field cytoquake_sim cytoquake_io)
cytoquake_test(test_minimizer cytoquake_sim cytoquake_io)
cytoquake_test(test_far_pair_model cytoquake_sim cytoquake_io)
cytoquake_test(test_nrm cytoquake_sim)
cytoquake_test(test_rates cytoquake_sim)
cytoquake_test(test_compartments cytoquake_sim)
cytoquake_test(test_filament_dynamics cytoquake_sim)
cytoquake_test(test_network_json cytoquake_sim cytoquake_io)
cytoquake_test(test_config_toml cytoquake_sim cytoquake_io)
cytoquake_test(test_matrix_market cytoquake_io)
cytoquake_test(test_spectrum cytoquake_stability)
cytoquake_test(test_hessian cytoquake_stability cytoquake_io)
cytoquake_test(test_measures cytoquake_stability Eigen3::Eigen)
target_link_libraries(test_spectrum PRIVATE ${CMAKE_DL_LIBS} PkgConfig::LAPACK)

# The command line end to end: exit codes, messages and outputs of the real binary.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Debian's python3 with python3-h5py (scripts/install-deps.sh): the way users read the files.
find_program(DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli PROPERTIES TIMEOUT 300)

# Serial against `mpirun -n 2` (OMPI_ALLOW_RUN_AS_ROOT is set inside: CI runs as root).
add_test(NAME mpi COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.py ${MPIEXEC_EXECUTABLE}
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(mpi PROPERTIES TIMEOUT 600 PROCESSORS 2)

cytoquake_test(test_trajectory cytoquake_io)
add_executable(trajectory_crash_driver trajectory_crash_driver.cpp)
target_link_libraries(trajectory_crash_driver PRIVATE cytoquake_io)
add_test(NAME trajectory_crash COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_crash_test.py
         $<TARGET_FILE:trajectory_crash_driver>)
set_tests_properties(trajectory_crash PROPERTIES TIMEOUT 300)
cytoquake_test(test_mechanochemistry cytoquake_sim)
cytoquake_test(test_simulation cytoquake_sim cytoquake_io)
add_test(NAME simulate COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/simulate_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(simulate PROPERTIES TIMEOUT 600)

# Stored reference outputs (tests/reference/README.md): the numbers of the bundled inputs,
# bit for bit. `make references` regenerates them (only in a commit that means to move them).
add_executable(reference_driver reference/reference_driver.cpp)
target_link_libraries(reference_driver PRIVATE cytoquake_sim cytoquake_io)
add_test(NAME reference COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_references.py
         $<TARGET_FILE:cytoquake> $<TARGET_FILE:reference_driver> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(reference PROPERTIES TIMEOUT 600)
