# The code generator, the robot descriptions, and the generic reference model used to check the generated code.
#
#   rmpwbc_urdf              URDF -> kinematic tree (host side; shared by the generator and the reference)
#   rmpwbc-codegen           the generator executable
#   rmpwbc::model_pat        INTERFACE: <build>/generated/rmpwbc/robots/pat_model.hpp   (struct rmpwbc::robots::Pat)
#   rmpwbc::model_mini_cheetah  ...                          mini_cheetah_model.hpp      (rmpwbc::robots::MiniCheetah)
#   rmpwbc::model_reference  run-time Featherstone recursions over the parsed tree (tests only)
#   model-eval               command-line evaluation of the models (codegen/README.md)
find_package(tinyxml2 REQUIRED)

add_library(rmpwbc_urdf STATIC urdf/urdf_parser.cpp)
add_library(rmpwbc::urdf ALIAS rmpwbc_urdf)
target_link_libraries(rmpwbc_urdf PUBLIC rmpwbc_options PRIVATE tinyxml2::tinyxml2)

add_executable(rmpwbc-codegen generator/main.cpp generator/model_emitter.cpp generator/expression_graph.cpp)
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(rmpwbc-codegen PRIVATE rmpwbc_urdf CLI11::CLI11)
# GCC 12 reports false -Wrestrict errors inside libstdc++ for `"literal" + std::string` (GCC bug 105329).
set(RMPWBC_HOST_TOOL_OPTIONS $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
target_compile_options(rmpwbc_urdf PRIVATE ${RMPWBC_HOST_TOOL_OPTIONS})
target_compile_options(rmpwbc-codegen PRIVATE ${RMPWBC_HOST_TOOL_OPTIONS})

set(RMPWBC_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${RMPWBC_GENERATED_DIR}/rmpwbc/robots)

# rmpwbc_generate_model(<robot> <CppStruct>): codegen/robots/<robot>.urdf -> rmpwbc::model_<robot>.
# Editing the URDF or rebuilding the generator regenerates the header; dependents build after it.
function(rmpwbc_generate_model robot struct_name)
  set(urdf ${CMAKE_CURRENT_SOURCE_DIR}/robots/${robot}.urdf)
  set(header ${RMPWBC_GENERATED_DIR}/rmpwbc/robots/${robot}_model.hpp)
  add_custom_command(
    OUTPUT ${header}
    COMMAND rmpwbc-codegen --urdf ${urdf} --struct ${struct_name} --output ${header} --report
    DEPENDS rmpwbc-codegen ${urdf}
    COMMENT "Generating the ${struct_name} model from ${robot}.urdf"
    VERBATIM)
  add_custom_target(rmpwbc_generate_${robot} DEPENDS ${header})
  add_library(rmpwbc_model_${robot} INTERFACE)
  add_library(rmpwbc::model_${robot} ALIAS rmpwbc_model_${robot})
  add_dependencies(rmpwbc_model_${robot} rmpwbc_generate_${robot})
  target_include_directories(rmpwbc_model_${robot} INTERFACE ${RMPWBC_GENERATED_DIR})
  target_link_libraries(rmpwbc_model_${robot} INTERFACE rmpwbc_options)
  set_property(TARGET rmpwbc_model_${robot} PROPERTY RMPWBC_URDF ${urdf})
endfunction()

rmpwbc_generate_model(pat Pat)
rmpwbc_generate_model(mini_cheetah MiniCheetah)

add_subdirectory(reference)
add_subdirectory(tools)
