#include "quadarm/control/operator_command.h"

namespace quadarm::control {

const char* toString(Mode mode) {
  switch (mode) {
    case Mode::Stand:
      return "stand";
    case Mode::Manipulation:
      return "manipulation";
    case Mode::LocoManipulation:
      return "locomanipulation";
  }
  return "?";
}

}  // namespace quadarm::control
