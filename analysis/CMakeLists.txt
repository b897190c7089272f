# Statistics, correlates and forecasting on arrays and networks (no file formats; io/ reads,
# apps/ wires). GSL for nonlinear fits and root finding, FFTW3 for spectra, igraph for the
# filament graph (components, Gomory-Hu trees).
add_library(cytoquake_analysis
  increments.cpp
  line_fit.cpp
  tail_statistics.cpp
  series_scaling.cpp
  energy_statistics.cpp
  filament_graph.cpp
  network_structure.cpp
  filament_displacement.cpp
  tension_entropy.cpp
  observables_params.cpp
  cycle_observables.cpp
  quantile.cpp
  sample_moments.cpp
  correlates.cpp
  kde.cpp
  forecast/labels.cpp
  forecast/spectrum_features.cpp
  pca.cpp
  classification_metrics.cpp
  forecast/splits.cpp
)
target_include_directories(cytoquake_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(cytoquake_analysis PUBLIC cxx_std_20)
target_link_libraries(cytoquake_analysis PUBLIC cytoquake_sim PRIVATE PkgConfig::GSL PkgConfig::FFTW3 PkgConfig::IGRAPH Eigen3::Eigen)

# The forecast's classifiers on libtorch (PyTorch's C++ frontend, Debian's libtorch-dev), apart
# so that the sanitized build (sim, analysis, io only) needs no libtorch.
if(NOT CYTOQUAKE_FUZZ)
  add_library(cytoquake_forecast_model forecast/model.cpp)
  target_link_libraries(cytoquake_forecast_model PUBLIC cytoquake_analysis PRIVATE ${TORCH_LIBRARIES})
endif()
