# The paper's push-recovery experiment: a sweep of push scenarios over forces x directions x instants x strategies x
# seeds (push_sweep), run on threads or branched from saved lead-ins in worker processes, resumable and in shards
# (push_sweep_branching, push_sweep_work_queue, push_sweep_runner), and its outputs: Table I, Fig. 4(c), CSV/JSON
# (push_sweep_outputs, push_sweep_figures).
add_library(rmpwbc_push_recovery STATIC push_sweep.cpp push_sweep_branching.cpp push_sweep_runner.cpp
            push_sweep_figures.cpp push_sweep_outputs.cpp)
add_library(rmpwbc::push_recovery ALIAS rmpwbc_push_recovery)
target_link_libraries(rmpwbc_push_recovery PUBLIC rmpwbc::pat_scenarios rmpwbc::progress_line Threads::Threads)
target_compile_definitions(rmpwbc_push_recovery PRIVATE
                           RMPWBC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg")
