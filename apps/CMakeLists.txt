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
  forecast_command.cpp
  forecast_plugin.cpp
  campaign_command.cpp
)
target_include_directories(cytoquake PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cytoquake PRIVATE cytoquake_sim cytoquake_io cytoquake_stability cytoquake_analysis cytoquake_allocator
                      nlohmann_json::nlohmann_json CLI11::CLI11 ${CMAKE_DL_LIBS})
# `forecast` loads the libtorch model library at run time (apps/forecast_plugin.hpp).
add_dependencies(cytoquake cytoquake_forecast_model)
target_compile_definitions(cytoquake PRIVATE CYTOQUAKE_FORECAST_PLUGIN_PATH="$<TARGET_FILE:cytoquake_forecast_model>")
