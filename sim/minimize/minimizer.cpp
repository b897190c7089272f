#include "sim/minimize/minimizer.hpp"

namespace cytoquake::sim {

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::ForceTolerance:
      return "force_tolerance";
    case StopReason::MaxIterations:
      return "max_iterations";
    case StopReason::LineSearchFailed:
      return "line_search_failed";
    case StopReason::Interrupted:
      return "interrupted";
  }
  return "unknown";
}

}  // namespace cytoquake::sim
