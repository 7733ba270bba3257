include(GoogleTest)

# vfreg_add_test(name SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s] [PREFIX p] [SERIAL]): one
# GoogleTest executable, its cases registered in ctest (with the labels, e.g. `ctest -L robot`;
# 300 s each by default; PREFIX before each ctest name, e.g. `ati.` so that `ctest -R ati` selects
# them; SERIAL: each case runs alone — whole real-time processes, which a loaded 2-core machine
# under a sanitizer would starve into overruns).
function(vfreg_add_test name)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT;PREFIX" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set(extra "")
  if(T_SERIAL)
    set(extra RUN_SERIAL TRUE)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock vfreg::warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${T_PREFIX}" PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}" ${extra})
endfunction()

# Test-only helpers: allocation counting (replaces global new) and shared fixtures.
add_library(vfreg_test_support STATIC support/allocation_counter.cpp)
target_include_directories(vfreg_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vfreg_test_support PRIVATE vfreg::warnings)

add_subdirectory(geometry)
add_subdirectory(proto)
add_subdirectory(server/registration)
add_subdirectory(server/fixture)
add_subdirectory(client/cli)
add_subdirectory(server/service)
add_subdirectory(robot)
add_subdirectory(scripts)
