// The experiment's configuration file (sim_host/config/mc-collision.cfg): every method parameter
// (methodParamKeys(): [rmp], [apf], [cbf], [wbc]) and the manoeuvre ([manoeuvre]), read with the project's strict
// reader (firmware/config/config_file.hpp): a file must name every key (a deleted line cannot bring back a
// default silently), may name no other (a misspelt key is refused), and every value must parse and lie in its
// range; errors name the file, the line and the key. mc-sim's per-key flags override the file's values.
#pragma once

#include <string>

#include "sim_host/experiments/self_collision/mc_collision_params.hpp"
#include "sim_host/experiments/self_collision/mc_collision_scenario.hpp"

namespace rmpwbc::sim::mc {

// Reads `text` (origin names it in errors) into p and m. Throws config::ConfigError or std::invalid_argument.
void parseExperimentConfig(const std::string& text, const std::string& origin, MethodParams& p, Manoeuvre& m);
// Reads the file at `path` (bounded, regular files only).
void loadExperimentConfig(const std::string& path, MethodParams& p, Manoeuvre& m);
// A complete file with these values (every key, with its unit and range as a comment).
std::string experimentConfigText(const MethodParams& p, const Manoeuvre& m);

}  // namespace rmpwbc::sim::mc
