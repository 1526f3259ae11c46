rmpwbc_add_test(test_config_file SOURCES test_config_file.cpp LIBS rmpwbc::config)
