// Reads a LocomotionConfig from a configuration file (firmware/config/config_file.hpp format) at start-up.
// readLocomotionConfig overlays the keys a file has (absent keys keep the defaults of locomotion_config.hpp and are
// recorded as missing); loadLocomotionConfig refuses a file that lacks any key. Unknown keys, malformed numbers and values
// outside their documented ranges are errors naming the file, line and key. Key names and units: see
// sim_host/config/pat.cfg, which sets every one of them.
#pragma once

#include <string>

#include "firmware/config/config_file.hpp"
#include "firmware/control/locomotion_config.hpp"

namespace rmpwbc::control {

// Overlays the keys of `file` onto `config`. Throws config::ConfigError.
void readLocomotionConfig(config::ConfigFile& file, LocomotionConfig& config);

// Loads the file at `path`: every key must be known (requireAllConsumed) and every key the controller reads must be
// present (requireAllPresent); the file must be a regular, non-empty text file (ConfigFile::load).
LocomotionConfig loadLocomotionConfig(const std::string& path);

}  // namespace rmpwbc::control
