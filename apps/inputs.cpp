#include "apps/usage_error.hpp"
#include "apps/inputs.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "io/config_toml.hpp"
#include "io/file_seal.hpp"
#include "io/format_error.hpp"
#include "io/network_json.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"

namespace cytoquake::app {

bool is_hdf5(const std::string& path) {
  // The superblock's signature is at 0 or, after a user block (cytoquake's seal), at 512, 1024,
  // 2048, ... (the HDF5 file format specification, "Superblock").
  std::ifstream in(path, std::ios::binary);
  for (std::uint64_t at = 0; in; at = at == 0 ? 512 : 2 * at) {
    char head[8] = {};
    in.seekg(static_cast<std::streamoff>(at));
    in.read(head, sizeof head);
    if (in.gcount() != 8) return false;
    if (std::equal(head, head + 8, io::kHdf5Signature)) return true;
  }
  return false;
}

std::vector<InputConfiguration> load_inputs(const std::string& input, const std::string& cfg_path,
                                            const std::string& snapshot_spec) {
  if (!std::filesystem::exists(input)) throw io::FormatError(input + ": no such file");
  std::error_code ec;
  if (std::filesystem::is_regular_file(input, ec) && std::filesystem::file_size(input, ec) == 0)
    throw io::FormatError(input + ": is empty (0 bytes): neither a network file nor an HDF5 trajectory");
  std::vector<InputConfiguration> out;
  if (!is_hdf5(input)) {
    if (!snapshot_spec.empty())
      throw UsageError(input + ": --snapshot applies to HDF5 trajectories, and this is a network file");
    const io::Config cfg = cfg_path.empty() ? io::Config{} : io::read_config(cfg_path);
    io::NetworkDocument doc = io::read_network(input, cfg.mechanics);
    out.push_back({input, std::move(doc.network), cfg.mechanics, -1, -1, 0.0, std::move(doc.meta)});
    return out;
  }
  if (!cfg_path.empty())
    throw UsageError(input + ": a trajectory carries its own parameters; --config applies to network files only");
  io::TrajectoryReader r(input);
  const io::Config cfg = io::read_run_config(r);
  const std::int64_t n = r.rows(io::kSnapshotsTable);
  const std::string spec = snapshot_spec.empty() ? std::to_string(n - 1) : snapshot_spec;
  for (const std::int64_t i : io::parse_snapshot_spec(spec, n, input))
    out.push_back({input + "#snapshot " + std::to_string(i), io::read_snapshot(r, i, cfg.mechanics), cfg.mechanics, i,
                   io::snapshot_cycle(r, i), r.value(io::kSnapshotsTable, "t", i), nlohmann::json::object()});
  return out;
}

}  // namespace cytoquake::app
