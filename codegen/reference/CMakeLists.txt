# Generic run-time rigid-body algorithms over the parsed URDF tree; the yardstick for the generated models.
add_library(rmpwbc_model_reference STATIC reference_model.cpp)
add_library(rmpwbc::model_reference ALIAS rmpwbc_model_reference)
target_link_libraries(rmpwbc_model_reference PUBLIC rmpwbc_urdf)
# GCC 12 with AVX-512 (RMPWBC_MARCH=native) reports false -Wmaybe-uninitialized and -Warray-bounds inside
# Eigen's AVX-512 kernels for 6-vectors.
target_compile_options(rmpwbc_model_reference PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>
                                                      $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
