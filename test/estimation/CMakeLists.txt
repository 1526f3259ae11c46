rmpwbc_add_test(test_state_estimator SOURCES test_state_estimator.cpp LIBS rmpwbc::estimation rmpwbc::model_pat)
