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
