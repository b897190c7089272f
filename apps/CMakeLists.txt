# The process-wide allocator policy, shared by the program and the simulation benchmarks.
add_library(cytoquake_allocator STATIC allocator.cpp)
target_include_directories(cytoquake_allocator PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(cytoquake main.cpp simulate.cpp)
target_include_directories(cytoquake PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cytoquake PRIVATE cytoquake_sim cytoquake_io cytoquake_stability cytoquake_allocator
                      CLI11::CLI11)
