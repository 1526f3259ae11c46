cmake_minimum_required(VERSION 3.22)
project(rmpwbc VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the controller's timing claims are made on optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RMPWBC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RMPWBC_SANITIZE_THREAD "Build with ThreadSanitizer (make tsan-test)" OFF)
option(RMPWBC_BUILD_TESTS "Build the test suite" ON)
option(RMPWBC_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(RMPWBC_NATIVE "Optimise for the build machine (-march=native); same as RMPWBC_MARCH=native" OFF)
# Target instruction set: empty = portable x86-64 (the default, CI's); x86-64-v3 = AVX2 + FMA, what the robot's
# computer (UP-Xtreme, Core i3-8145UE) runs, for building its image on another machine; native = this machine.
set(RMPWBC_MARCH "" CACHE STRING "-march value for the project's code (empty: portable x86-64)")
if(RMPWBC_NATIVE)
  set(RMPWBC_MARCH native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Warnings as errors for the project's own code only; third-party headers are included as SYSTEM.
add_library(rmpwbc_warnings INTERFACE)
target_compile_options(rmpwbc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Werror)

add_library(rmpwbc_options INTERFACE)
target_link_libraries(rmpwbc_options INTERFACE rmpwbc_warnings Eigen3::Eigen)
target_include_directories(rmpwbc_options INTERFACE ${PROJECT_SOURCE_DIR})
# Fixed-size Eigen objects live inside std::array and plain structs; C++17 aligned new covers heap cases at start-up.
target_compile_definitions(rmpwbc_options INTERFACE EIGEN_MPL2_ONLY)
# Eigen refuses fixed-size objects above 128 KiB at compile time; the MPC's QP (A_in 240 x 120 doubles, 225 KiB)
# is one. Raised for every translation unit alike (one value project-wide); such objects live in preallocated
# members, never on a real-time stack.
target_compile_definitions(rmpwbc_options INTERFACE EIGEN_STACK_ALLOCATION_LIMIT=1048576)
# Products whose rows + columns + depth stay below 64 are evaluated coefficient by coefficient instead of through
# Eigen's blocked GEMM kernel (default threshold 20): the controller's products are 3-14 rows by 12 (null-space
# projection, Kalman filter, RMP pullbacks), where the kernel's packing costs more than the arithmetic. Measured
# on push-sweep trials: 3-4 % less CPU overall (docs/timing.md, "Simulation speed"). One value project-wide, like the limit above.
target_compile_definitions(rmpwbc_options INTERFACE EIGEN_GEMM_TO_COEFFBASED_THRESHOLD=64)
if(RMPWBC_MARCH)
  # With AVX/AVX-512, GCC 12 reports -Wmaybe-uninitialized (the `__Y = __Y` idiom of its intrinsics headers) and
  # -Warray-bounds / -Wstringop-overflow (512-bit loads of 3-vectors on paths Eigen never takes) inside Eigen's
  # packet code, at the point where it is inlined into ours, which -isystem does not silence. The portable build
  # (the default, and CI's) keeps them as errors.
  target_compile_options(rmpwbc_options INTERFACE -march=${RMPWBC_MARCH}
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds -Wno-stringop-overflow>)
endif()
if(RMPWBC_SANITIZE)
  # -fno-sanitize-recover: an undefined-behaviour report stops the test (by default UBSan prints and goes on, and
  # the test could still pass).
  target_compile_options(rmpwbc_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                                  -fno-omit-frame-pointer)
  target_link_options(rmpwbc_options INTERFACE -fsanitize=address,undefined)
endif()
if(RMPWBC_SANITIZE_THREAD)
  # -Wno-tsan: GCC warns (an error under -Werror) that ThreadSanitizer cannot see atomic_thread_fence, which Boost.Asio
  # uses inside the live view's server (firmware/telemetry/). The tests under ThreadSanitizer do not run that server;
  # its threads are checked by the Release and ASan builds' tests instead.
  target_compile_options(rmpwbc_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer
                                                  $<$<CXX_COMPILER_ID:GNU>:-Wno-tsan>)
  target_link_options(rmpwbc_options INTERFACE -fsanitize=thread)
endif()

# Adds every subfolder of the calling folder that has a CMakeLists.txt: each such folder is one module, so a new
# module needs no edit here.
function(rmpwbc_add_module_folders)
  file(GLOB _modules LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _modules)
  foreach(_module ${_modules})
    if(IS_DIRECTORY ${_module} AND EXISTS ${_module}/CMakeLists.txt)
      add_subdirectory(${_module})
    endif()
  endforeach()
endfunction()

# Each part of the tree owns its CMakeLists.txt. Order matters only for the code generator, which must exist
# before the generated model is requested.
add_subdirectory(codegen)
add_subdirectory(firmware)
add_subdirectory(hal)
add_subdirectory(sim_host)
add_subdirectory(tools/pat_log)
add_subdirectory(tools/replay)

if(RMPWBC_BUILD_TESTS OR RMPWBC_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(test)
endif()

# The programs the kernel test bench (make kernel-test, scripts/kernel-test/) puts into its initramfs: those of
# this list that exist in this tree (the robot executables may not yet), for the Makefile to build.
set(_kernel_test_targets "")
foreach(_target test_socketcan test_candump_log pat-motor-emulator pat-firmware pat-ctl uinput_gamepad)
  if(TARGET ${_target})
    list(APPEND _kernel_test_targets ${_target})
  endif()
endforeach()
string(REPLACE ";" "\n" _kernel_test_lines "${_kernel_test_targets}")
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/kernel-test-targets.txt CONTENT "${_kernel_test_lines}\n")

# The robot computer's Debian package (make package; packaging/).
add_subdirectory(packaging)
