add_executable(cytoquake main.cpp simulate.cpp)
target_include_directories(cytoquake PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cytoquake PRIVATE cytoquake_sim cytoquake_io cytoquake_stability CLI11::CLI11)
