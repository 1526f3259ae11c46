// Turns a parsed robot tree into the generated model header (see docs/model-api.md).
#pragma once

#include <map>
#include <string>

#include "codegen/urdf/robot_tree.hpp"

namespace rmpwbc::codegen {

struct EmitReport {
  std::map<std::string, int> operations;  // arithmetic operations per generated function
};

// `struct_name` is the C++ struct (e.g. "Pat"); the header defines rmpwbc::robots::<struct_name>.
std::string emitModelHeader(const RobotTree& tree, const std::string& struct_name, EmitReport* report = nullptr);

}  // namespace rmpwbc::codegen
