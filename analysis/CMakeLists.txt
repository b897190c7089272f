# Statistics, correlates and forecasting on arrays and networks (no file formats; io/ reads,
# apps/ wires). GSL for nonlinear fits and root finding, FFTW3 for spectra, igraph for the
# filament graph (components, Gomory-Hu trees).
# The arrays-only part of the forecast (splits, PCA, areas, moments), shared with the libtorch
# plugin below: position-independent objects, none of them on a simulation hot path.
add_library(cytoquake_forecast_core OBJECT
  sample_moments.cpp
  pca.cpp
  classification_metrics.cpp
  forecast/splits.cpp
)
set_target_properties(cytoquake_forecast_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(cytoquake_forecast_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(cytoquake_forecast_core PUBLIC cxx_std_20)
target_link_libraries(cytoquake_forecast_core PRIVATE Eigen3::Eigen)

add_library(cytoquake_analysis
  $<TARGET_OBJECTS:cytoquake_forecast_core>
  increments.cpp
  line_fit.cpp
  tail_statistics.cpp
  series_scaling.cpp
  energy_statistics.cpp
  filament_graph.cpp
  unit_capacity_flow.cpp
  network_structure.cpp
  filament_displacement.cpp
  tension_entropy.cpp
  observables_params.cpp
  cycle_observables.cpp
  quantile.cpp
  correlates.cpp
  kde.cpp
  forecast/labels.cpp
  forecast/spectrum_features.cpp
  forecast/input_spec.cpp
)
target_include_directories(cytoquake_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(cytoquake_analysis PUBLIC cxx_std_20)
target_link_libraries(cytoquake_analysis PUBLIC cytoquake_sim PRIVATE PkgConfig::GSL PkgConfig::FFTW3 PkgConfig::IGRAPH Eigen3::Eigen)

# The forecast's classifiers and experiment on libtorch (PyTorch's C++ frontend, Debian's
# libtorch-dev) in a shared library that `cytoquake forecast` loads when it runs: libtorch's
# start-up costs about a second, which no other command should pay; and apart so that the
# sanitized build (sim, analysis, io only) needs no libtorch.
if(NOT CYTOQUAKE_FUZZ)
  add_library(cytoquake_forecast_model SHARED forecast/model.cpp forecast/experiment.cpp
              $<TARGET_OBJECTS:cytoquake_forecast_core>)
  target_include_directories(cytoquake_forecast_model PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_features(cytoquake_forecast_model PUBLIC cxx_std_20)
  target_link_libraries(cytoquake_forecast_model PRIVATE ${TORCH_LIBRARIES} Eigen3::Eigen)
endif()
