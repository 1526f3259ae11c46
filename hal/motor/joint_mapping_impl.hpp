// Template part of joint_mapping.hpp (included from there).
#pragma once

#include <cmath>

namespace rmpwbc::hal::motor {

template <std::size_t kJoints>
MappingError validateMapping(const std::array<JointMotorMap, kJoints>& mapping, int& bad_joint) {
  for (std::size_t i = 0; i < kJoints; ++i) {
    bad_joint = static_cast<int>(i);
    const JointMotorMap& m = mapping[i];
    if (m.motor_id == 0 || m.motor_id > 0xFF) return MappingError::kBadMotorId;
    for (std::size_t j = 0; j < i; ++j) {
      if (mapping[j].motor_id == m.motor_id) return MappingError::kDuplicateId;
    }
    if (m.direction != 1 && m.direction != -1) return MappingError::kBadDirection;
    if (!std::isfinite(m.ratio) || m.ratio <= 0.0) return MappingError::kBadRatio;
    if (!std::isfinite(m.zero_offset)) return MappingError::kBadOffset;
    if (static_cast<int>(m.type) < 0 || static_cast<int>(m.type) >= kMotorTypeCount) {
      return MappingError::kBadMotorType;
    }
  }
  bad_joint = -1;
  return MappingError::kNone;
}

}  // namespace rmpwbc::hal::motor
