#include "apps/forecast_plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/format_error.hpp"

namespace cytoquake::app {

namespace {

constexpr const char* kLibrary = "libcytoquake_forecast_model.so";

analysis::ForecastPluginEntry load_entry() {
  static analysis::ForecastPluginEntry entry = nullptr;
  if (entry) return entry;
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("CYTOQUAKE_FORECAST_PLUGIN"); env && *env) {
    candidates.emplace_back(env);
  } else {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back((self.parent_path() / kLibrary).string());
#ifdef CYTOQUAKE_FORECAST_PLUGIN_PATH
    candidates.emplace_back(CYTOQUAKE_FORECAST_PLUGIN_PATH);
#endif
  }
  std::string tried;
  for (const std::string& path : candidates) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path + ": no such file";
      continue;
    }
    // Never closed: libtorch does not support being unloaded.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += "\n  " + path + ": " + dlerror();
      continue;
    }
    void* symbol = dlsym(handle, analysis::kForecastPluginEntry);
    if (!symbol) {
      tried += "\n  " + path + ": no " + analysis::kForecastPluginEntry + " (a library of another version)";
      continue;
    }
    entry = reinterpret_cast<analysis::ForecastPluginEntry>(symbol);
    return entry;
  }
  throw std::runtime_error(std::string("forecast: cannot load its model library ") + kLibrary +
                           " (built with the program; CYTOQUAKE_FORECAST_PLUGIN=PATH names it):" + tried);
}

}  // namespace

analysis::ExperimentResult run_forecast_experiment_plugin(const std::vector<analysis::ForecastRun>& runs,
                                                          const analysis::ExperimentOptions& options) {
  const analysis::ForecastPluginEntry entry = load_entry();
  analysis::ExperimentResult result;
  std::string error;
  switch (entry(runs, options, result, error)) {
    case 0: return result;
    case 1: throw io::FormatError(error);
    default: throw std::runtime_error(error);
  }
}

}  // namespace cytoquake::app
