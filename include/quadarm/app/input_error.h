#pragma once
// Bad user input (a scenario or model file, a command-line value). The message is one line that
// names the file, the field, what was expected and what was found; the CLI prints it and exits 2.
#include <stdexcept>
#include <string>

namespace quadarm::app {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace quadarm::app
