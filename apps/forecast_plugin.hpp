#pragma once
// The forecast's experiment runs in a shared library (libcytoquake_forecast_model.so, with
// libtorch) that is loaded only when `cytoquake forecast` needs it: linked into the program,
// libtorch's start-up would add about a second to every command.
#include <vector>

#include "analysis/forecast/experiment.hpp"

namespace cytoquake::app {

/// analysis::run_forecast_experiment through the library, looked for in $CYTOQUAKE_FORECAST_PLUGIN
/// (a path), beside the program, and where the build put it. Throws io::FormatError for bad
/// input (the experiment's std::invalid_argument), std::runtime_error for a library that cannot
/// be found or loaded (naming the places looked in) and for other failures.
analysis::ExperimentResult run_forecast_experiment_plugin(const std::vector<analysis::ForecastRun>& runs,
                                                          const analysis::ExperimentOptions& options);

}  // namespace cytoquake::app
