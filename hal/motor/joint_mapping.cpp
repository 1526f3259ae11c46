#include "hal/motor/joint_mapping.hpp"

namespace rmpwbc::hal::motor {

std::array<JointMotorMap, kPatJointCount> patJointMapping() {
  return {{
      {"left_abduction", 1, MotorType::kAk60_6, 1, 1.0, 0.0},
      {"left_hip", 2, MotorType::kAk80_9, 1, 1.0, 0.0},
      {"left_knee", 3, MotorType::kAk80_9, 1, kPatKneeBeltRatio, 0.0},
      {"right_abduction", 4, MotorType::kAk60_6, -1, 1.0, 0.0},
      {"right_hip", 5, MotorType::kAk80_9, -1, 1.0, 0.0},
      {"right_knee", 6, MotorType::kAk80_9, -1, kPatKneeBeltRatio, 0.0},
  }};
}

const char* toString(MappingError error) {
  switch (error) {
    case MappingError::kNone: return "ok";
    case MappingError::kBadMotorId: return "motor id must be 1..255";
    case MappingError::kDuplicateId: return "two joints share a motor id";
    case MappingError::kBadDirection: return "direction must be +1 or -1";
    case MappingError::kBadRatio: return "belt ratio must be finite and positive";
    case MappingError::kBadOffset: return "zero offset must be finite";
    case MappingError::kBadMotorType: return "unknown motor type";
  }
  return "unknown mapping error";
}

}  // namespace rmpwbc::hal::motor
