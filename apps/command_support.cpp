#include "apps/command_support.hpp"

#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace cytoquake::app {

io::Config load_config(const std::string& path) { return path.empty() ? io::Config{} : io::read_config(path); }

void refuse_overwrite(const std::string& path, bool force) {
  if (!force && std::filesystem::exists(path))
    throw std::runtime_error(path + ": output file exists (use --force to overwrite)");
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw std::runtime_error(path + ": directory " + dir.string() + " does not exist");
}

std::string fixed(double v, int prec) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

bool launched_on_several_processes() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* s = std::getenv(v)) {
      try {
        if (std::stoi(s) > 1) return true;
      } catch (const std::exception&) {
      }
    }
  return false;
}

}  // namespace cytoquake::app
