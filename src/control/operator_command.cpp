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

const char* toString(ArmTarget target) {
  switch (target) {
    case ArmTarget::Joints:
      return "joints";
    case ArmTarget::World:
      return "world";
    case ArmTarget::Heading:
      return "heading";
  }
  return "?";
}

}  // namespace quadarm::control
