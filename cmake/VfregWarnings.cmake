# vfreg_warnings: an interface target every vfreg target links PRIVATE for the project's warning set.
add_library(vfreg_warnings INTERFACE)
add_library(vfreg::warnings ALIAS vfreg_warnings)
target_compile_options(vfreg_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
if(VFREG_NATIVE)
  target_compile_options(vfreg_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
