# Pat's fault table: each fault class injected into a stepping run, the supervisor's reaction checked against its
# definition (pat-sim faults).
add_library(rmpwbc_fault_injection STATIC pat_fault_injection.cpp)
add_library(rmpwbc::fault_injection ALIAS rmpwbc_fault_injection)
target_link_libraries(rmpwbc_fault_injection PUBLIC rmpwbc::pat_scenarios)
target_compile_definitions(rmpwbc_fault_injection PRIVATE
                           RMPWBC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg")
