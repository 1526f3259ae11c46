rmpwbc_add_test(test_config_file SOURCES test_config_file.cpp LIBS rmpwbc::config)
rmpwbc_add_test(test_config_overrides SOURCES test_config_overrides.cpp LIBS rmpwbc::config)
