add_executable(bench_mechanics bench_mechanics.cpp)
target_link_libraries(bench_mechanics PRIVATE cytoquake_sim cytoquake_io benchmark::benchmark)
target_compile_definitions(bench_mechanics PRIVATE CYTOQUAKE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
