add_executable(cytoquake main.cpp)
target_link_libraries(cytoquake PRIVATE cytoquake_sim cytoquake_io cytoquake_stability CLI11::CLI11)
