# The robot-independent description types the generated models fill in.
add_library(rmpwbc_model_description INTERFACE)
add_library(rmpwbc::model_description ALIAS rmpwbc_model_description)
target_link_libraries(rmpwbc_model_description INTERFACE rmpwbc_options)
