// libFuzzer target: the configuration reader, through the locomotion keys (every getter kind). Errors are
// ConfigError (expected); any other exception or a crash is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/config/config_file.hpp"
#include "firmware/control/locomotion_config_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    rmpwbc::config::ConfigFile file = rmpwbc::config::ConfigFile::parse(text, "fuzz.cfg");
    rmpwbc::control::LocomotionConfig config;
    rmpwbc::control::readLocomotionConfig(file, config);
    file.requireAllConsumed();
    file.requireAllPresent();
  } catch (const rmpwbc::config::ConfigError&) {
  }
  return 0;
}
