// The JSON Schemas of the run logs' channels (schema encoding "jsonschema", message encoding "json").
//   Foxglove's well-known schemas, by their names, so that its panels understand the messages:
//     foxglove.FrameTransforms  (the 3D panel's transform tree: world -> body -> links)
//     foxglove.SceneUpdate      (capsules, footholds, stepping regions, the push arrow)
//   and the project's own (Plot / Raw Messages / State Transitions panels):
//     rmpwbc.JointStates, rmpwbc.BaseState, rmpwbc.ControllerStatus, rmpwbc.SensorFrame, rmpwbc.Timing, rmpwbc.Feet,
//     rmpwbc.Lifecycle (pat-firmware),
//     rmpwbc.RobotDescription ({"data": URDF text}, as std_msgs/String carries it).
// Every schema lists its fields as "required": the log tests check every message against its schema.
#pragma once

#include <string_view>

namespace rmpwbc::log::schemas {

struct NamedSchema {
  std::string_view name;
  std::string_view json;
};

const NamedSchema& frameTransforms();
const NamedSchema& sceneUpdate();
const NamedSchema& jointStates();
const NamedSchema& baseState();
const NamedSchema& controllerStatus();
const NamedSchema& sensorFrame();
const NamedSchema& timing();
const NamedSchema& feet();
const NamedSchema& lifecycle();
const NamedSchema& robotDescription();

}  // namespace rmpwbc::log::schemas
