# Per-thread heap-allocation counting by interposing malloc and operator new: the robot program reports its
# control thread's count (it must stay zero after start-up), and the tests use it to prove allocation-free ticks.
add_library(rmpwbc_hal_alloc STATIC heap_allocation_counter.cpp)
add_library(rmpwbc::hal_alloc ALIAS rmpwbc_hal_alloc)
target_link_libraries(rmpwbc_hal_alloc PUBLIC rmpwbc_options)
# Under the sanitizers their allocator owns malloc: the interposer is left out and counting reports unavailable.
if(RMPWBC_SANITIZE OR RMPWBC_SANITIZE_THREAD)
  target_compile_definitions(rmpwbc_hal_alloc PUBLIC RMPWBC_SANITIZED=1)
endif()
