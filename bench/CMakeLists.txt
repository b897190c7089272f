add_executable(bench_mechanics bench_mechanics.cpp)
target_link_libraries(bench_mechanics PRIVATE cytoquake_sim cytoquake_io benchmark::benchmark)
target_compile_definitions(bench_mechanics PRIVATE CYTOQUAKE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(bench_stability bench_stability.cpp)
target_link_libraries(bench_stability PRIVATE cytoquake_sim cytoquake_io cytoquake_stability benchmark::benchmark
                      PkgConfig::LAPACK)
target_compile_definitions(bench_stability PRIVATE CYTOQUAKE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(bench_simulation bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE cytoquake_sim cytoquake_analysis cytoquake_io cytoquake_allocator benchmark::benchmark)
target_compile_definitions(bench_simulation PRIVATE CYTOQUAKE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(bench_trajectory bench_trajectory.cpp)
target_link_libraries(bench_trajectory PRIVATE cytoquake_io benchmark::benchmark)
