// A small hand-written biped description for the simulator's tests: Pat's kinematic layout and roughly its
// inertias (data sheet), written directly as a model::RobotDescription so the simulator can be tested without the
// code generator. Not a substitute for the generated description: the Pat tests use that one.
#pragma once

#include "firmware/model/robot_description.hpp"

namespace rmpwbc::test {

inline constexpr model::Mat3 kIdentity3{1, 0, 0, 0, 1, 0, 0, 0, 1};

constexpr model::BodyDescription testLink(const char* name, int parent, const char* joint, model::Vec3 t,
                                          model::Vec3 axis, double lo, double hi, double mass, model::Vec3 com,
                                          model::Mat3 inertia, double gear) {
  return model::BodyDescription{name, parent, joint, t, kIdentity3, axis, lo, hi, 30.0, 30.0, 0.01, 0.2,
                                mass, com, inertia, gear, gear, 63e-6, "test"};
}

inline constexpr model::RobotDescription<7, 2, 4, 2> kTestBiped{
    "test_biped",
    {{
        {"base", -1, "", {0, 0, 0}, kIdentity3, {0, 0, 1}, 0, 0, 0, 0, 0, 0, 2.5, {0, 0, -0.10},
         {0.033, 0, 0, 0, 0.034, 0, 0, 0, 0.009}, 1, 1, 0, ""},
        testLink("l_abad", 0, "l_abad_joint", {-0.047, 0.045, -0.068}, {1, 0, 0}, -0.8, 0.8, 0.54, {0.05, 0, 0},
                 {439e-6, 0, 0, 0, 759e-6, 0, 0, 0, 498e-6}, 6),
        testLink("l_thigh", 1, "l_hip_joint", {0.059, 0.015, 0}, {0, 1, 0}, -2.0, 1.5, 0.684, {0, 0.016, -0.02},
                 {1983e-6, 245e-6, 13e-6, 245e-6, 2103e-6, 1.5e-6, 13e-6, 1.5e-6, 408e-6}, 9),
        testLink("l_shank", 2, "l_knee_joint", {0.017, 0.056, -0.208}, {0, 1, 0}, 0.1, 2.6, 0.064, {0, 0, -0.061},
                 {245e-6, 0, 0, 0, 248e-6, 0, 0, 0, 6e-6}, 14),
        testLink("r_abad", 0, "r_abad_joint", {-0.047, -0.045, -0.068}, {1, 0, 0}, -0.8, 0.8, 0.54, {0.05, 0, 0},
                 {439e-6, 0, 0, 0, 759e-6, 0, 0, 0, 498e-6}, 6),
        testLink("r_thigh", 4, "r_hip_joint", {0.059, -0.015, 0}, {0, 1, 0}, -2.0, 1.5, 0.684, {0, -0.016, -0.02},
                 {1983e-6, -245e-6, 13e-6, -245e-6, 2103e-6, -1.5e-6, 13e-6, -1.5e-6, 408e-6}, 9),
        testLink("r_shank", 5, "r_knee_joint", {0.017, -0.056, -0.208}, {0, 1, 0}, 0.1, 2.6, 0.064,
                 {0, 0, -0.061}, {245e-6, 0, 0, 0, 248e-6, 0, 0, 0, 6e-6}, 14),
    }},
    {{{"l_foot", 3, {0, 0, -0.23}}, {"r_foot", 6, {0, 0, -0.23}}}},
    {{{"l_thigh_capsule", 2, {0, 0, 0}, {0.017, 0.056, -0.208}, 0.015},
      {"l_shank_capsule", 3, {0, 0, 0}, {0, 0, -0.20}, 0.015},
      {"r_thigh_capsule", 5, {0, 0, 0}, {0.017, -0.056, -0.208}, 0.015},
      {"r_shank_capsule", 6, {0, 0, 0}, {0, 0, -0.20}, 0.015}}},
    {0, 1},
    0.01,
    2.5 + 2 * (0.54 + 0.684 + 0.064)};

}  // namespace rmpwbc::test
