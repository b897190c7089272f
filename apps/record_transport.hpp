#pragma once
// Trajectory records as JSON text, for records that travel between MPI processes (doubles
// round-trip exactly; NaN travels as null): `modes` spread over processes and the streaming
// analysis of `simulate` under mpirun.
#include <nlohmann/json.hpp>
#include <vector>

#include "io/trajectory.hpp"

namespace cytoquake::app {

nlohmann::json doubles_json(const std::vector<double>& values);
std::vector<double> doubles_from_json(const nlohmann::json& a);
nlohmann::json record_json(const io::Record& r);
io::Record record_from_json(const nlohmann::json& j);

}  // namespace cytoquake::app
