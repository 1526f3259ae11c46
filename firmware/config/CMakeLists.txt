# Start-up configuration files (strict INI-like reader). Never linked into code that runs on the tick path.
add_library(rmpwbc_config STATIC config_file.cpp config_overrides.cpp)
add_library(rmpwbc::config ALIAS rmpwbc_config)
target_link_libraries(rmpwbc_config PUBLIC rmpwbc_options)
