# File formats: network JSON, parameter TOML, HDF5 trajectories and run files, Matrix Market, VTK.
add_library(cytoquake_io
  atomic_file.cpp
  bounded_json.cpp
  network_json.cpp
  config_toml.cpp
  matrix_market.cpp
  text_series.cpp
  campaign_plan.cpp
  stats_report.cpp
  forecast_report.cpp
  observables_file.cpp
  vtk.cpp
  record_fields.cpp
  file_seal.cpp
  trajectory.cpp
  run_file.cpp
)
target_link_libraries(cytoquake_io PUBLIC cytoquake_sim cytoquake_analysis nlohmann_json::nlohmann_json
                      PRIVATE tomlplusplus::tomlplusplus PkgConfig::HDF5 ZLIB::ZLIB)
