# The process-wide allocator policy, shared by the program and the simulation benchmarks.
add_library(cytoquake_allocator STATIC allocator.cpp)
target_include_directories(cytoquake_allocator PUBLIC ${PROJECT_SOURCE_DIR})

# The command line: main.cpp parses, each command has its file, the helpers theirs.
add_executable(cytoquake
  main.cpp
  command_support.cpp
  inputs.cpp
  spectrum_choice.cpp
  stability_spec.cpp
  work_sharing.cpp
  network_commands.cpp
  params_command.cpp
  modes_command.cpp
  crosscheck_command.cpp
  export_command.cpp
  simulate_command.cpp
  stats_command.cpp
  record_transport.cpp
  stability_stream.cpp
  stats_run_measures.cpp
  observe_command.cpp
)
target_include_directories(cytoquake PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cytoquake PRIVATE cytoquake_sim cytoquake_io cytoquake_stability cytoquake_analysis cytoquake_allocator
                      nlohmann_json::nlohmann_json CLI11::CLI11)
