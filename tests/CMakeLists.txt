# The tests mirror the source folders: one GoogleTest program per folder, built from the
# test files of that folder's units (tests/sim/mechanics/test_force_field.cpp tests
# sim/mechanics/force_field.*), with the shared builders and helpers of tests/support/.
include(GoogleTest)

add_library(cytoquake_test_support INTERFACE)
target_include_directories(cytoquake_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cytoquake_test_support INTERFACE
  CYTOQUAKE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  CYTOQUAKE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/io/data")

# cytoquake_test_folder(NAME DIR LIBS...): every test_*.cpp of DIR in one program.
function(cytoquake_test_folder name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} cytoquake_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

cytoquake_test_folder(test_sim_core sim/core cytoquake_sim cytoquake_io)
cytoquake_test_folder(test_sim_mechanics_terms sim/mechanics/terms cytoquake_sim cytoquake_io Eigen3::Eigen)
cytoquake_test_folder(test_sim_mechanics sim/mechanics cytoquake_sim cytoquake_io)
cytoquake_test_folder(test_sim_minimize sim/minimize cytoquake_sim cytoquake_io Eigen3::Eigen)
cytoquake_test_folder(test_sim_chemistry sim/chemistry cytoquake_sim)
cytoquake_test_folder(test_sim_run sim/run cytoquake_sim cytoquake_io)
cytoquake_test_folder(test_io io cytoquake_sim cytoquake_io)
cytoquake_test_folder(test_analysis analysis cytoquake_analysis PkgConfig::FFTW3 PkgConfig::IGRAPH Eigen3::Eigen)
# The command line's own units (header-only), beside its end-to-end tests in tests/apps/*.py.
cytoquake_test_folder(test_apps apps)
target_include_directories(test_apps PRIVATE ${PROJECT_SOURCE_DIR})
if(CYTOQUAKE_FUZZ)
  # The sanitized build (docs/reliability.md): the fuzz targets and the programs above only.
  add_subdirectory(fuzz)
  return()
endif()

cytoquake_test_folder(test_analysis_forecast analysis/forecast cytoquake_forecast_model cytoquake_analysis Eigen3::Eigen)
cytoquake_test_folder(test_stability stability cytoquake_stability cytoquake_io Eigen3::Eigen PkgConfig::LAPACK
                      ${CMAKE_DL_LIBS})

# The command line end to end: exit codes, messages and outputs of the real binary.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Debian's python3 with python3-h5py (scripts/install-deps.sh): the way users read the files.
find_program(DEBIAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli PROPERTIES TIMEOUT 300)

add_test(NAME stats COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/apps/stats_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(stats PROPERTIES TIMEOUT 300)

add_test(NAME forecast COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/apps/forecast_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(forecast PROPERTIES TIMEOUT 600)

add_test(NAME campaign COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/apps/campaign_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data ${MPIEXEC_EXECUTABLE})
set_tests_properties(campaign PROPERTIES TIMEOUT 900 PROCESSORS 2)

# Serial against `mpirun -n 2` (OMPI_ALLOW_RUN_AS_ROOT is set inside: CI runs as root).
add_test(NAME mpi COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_test.py ${MPIEXEC_EXECUTABLE}
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(mpi PROPERTIES TIMEOUT 600 PROCESSORS 2)

add_test(NAME simulate COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/apps/simulate_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(simulate PROPERTIES TIMEOUT 600)

# Full and read-only filesystems, damaged trajectories, a reader during kill -9 (docs/reliability.md).
add_test(NAME fault_injection COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/apps/fault_injection_test.py
         $<TARGET_FILE:cytoquake> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(fault_injection PROPERTIES TIMEOUT 600)

add_executable(trajectory_crash_driver io/trajectory_crash_driver.cpp)
target_link_libraries(trajectory_crash_driver PRIVATE cytoquake_io)
add_test(NAME trajectory_crash COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/io/trajectory_crash_test.py
         $<TARGET_FILE:trajectory_crash_driver>)
set_tests_properties(trajectory_crash PROPERTIES TIMEOUT 300)

# Stored reference outputs (tests/reference/README.md): the numbers of the bundled inputs,
# bit for bit. `make references` regenerates them (only in a commit that means to move them).
add_executable(reference_driver reference/reference_driver.cpp)
target_link_libraries(reference_driver PRIVATE cytoquake_sim cytoquake_io)
add_test(NAME reference COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_references.py
         $<TARGET_FILE:cytoquake> $<TARGET_FILE:reference_driver> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(reference PROPERTIES TIMEOUT 600)

# The module map of docs/architecture.md on every #include of the sources.
add_test(NAME layering COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/layering_test.py ${PROJECT_SOURCE_DIR})

# The before/after comparison of simulator changes (scripts/physics_comparison.py).
add_test(NAME physics_comparison COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/physics_comparison_test.py
         ${PROJECT_SOURCE_DIR})
# The campaign validation tables (scripts/campaign_tables.py).
add_test(NAME campaign_tables COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/campaign_tables_test.py
         ${PROJECT_SOURCE_DIR})

# The figures docs/ quotes from commands, rerun (scripts/doc_figures.py; `make doc-figures`
# rewrites them).
add_test(NAME doc_figures COMMAND ${DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/doc_figures.py ${CMAKE_BINARY_DIR}
         --check)
set_tests_properties(doc_figures PROPERTIES TIMEOUT 600)
