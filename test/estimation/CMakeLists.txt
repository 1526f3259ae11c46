rmpwbc_add_test(test_state_estimator SOURCES test_state_estimator.cpp LIBS rmpwbc::estimation rmpwbc::model_pat LABELS estimation)
rmpwbc_add_test(test_euler_zyx SOURCES test_euler_zyx.cpp LIBS rmpwbc::estimation LABELS estimation)
