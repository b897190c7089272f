// `cytoquake params`: every parameter key at its default, with its unit and valid values.
#include <iostream>

#include "apps/commands.hpp"
#include "io/config_toml.hpp"

namespace cytoquake::app {

int cmd_params(bool bounds) {
  if (bounds) {
    std::cout << io::describe_config_bounds();
    return 0;
  }
  std::cout << "# cytoquake parameters: every key of a condition or parameter file at its default\n"
               "# (docs/parameters.md); a file may list any subset of them.\n"
            << io::describe_config_keys();
  return 0;
}

}  // namespace cytoquake::app
