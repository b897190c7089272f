#pragma once
// A malformed or contradictory command line, whatever the files hold: flags that exclude
// each other, an option that needs another, a malformed option value. main() reports it
// with exit status 2 (kExitUsage in apps/commands.hpp).
#include <stdexcept>

namespace cytoquake::app {

class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace cytoquake::app
