#pragma once
// The network interchange format (JSON), documented in docs/network-format.md.
#include <nlohmann/json.hpp>
#include <string>

#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::io {

struct NetworkDocument {
  sim::Network network;
  nlohmann::json meta = nlohmann::json::object();  ///< free-form, carried through unchanged
};

/// Parses and validates a network document. `source` names the input in error messages.
/// Absent `cylinder_monomers`: every cylinder's rest length is its bead distance rounded to
/// whole monomers. Throws FormatError naming the file and the element.
NetworkDocument parse_network(const std::string& text, const sim::MechanicsParams& params, const std::string& source);
NetworkDocument read_network(const std::string& path, const sim::MechanicsParams& params);

/// Serialises with full double precision (every number round-trips exactly).
std::string format_network(const NetworkDocument& doc);
/// Atomic write: a failure leaves no partial file.
void write_network(const std::string& path, const NetworkDocument& doc);

}  // namespace cytoquake::io
