// libFuzzer target: the URDF parser. Errors are UrdfError (expected); any other exception or a crash is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "codegen/urdf/robot_tree.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)rmpwbc::codegen::parseUrdfString(text, "fuzz.urdf");
  } catch (const rmpwbc::codegen::UrdfError&) {
  }
  return 0;
}
