# Each tests/<module>/test_*.cpp is one GoogleTest executable; ctest lists every test case.
# Tests that read ../shared/data find it through MIMIC_DATA_DIR (tests/test_data.h). Where it
# is absent they GTEST_SKIP with the reason; SKIP_REGULAR_EXPRESSION makes ctest count them as
# skipped ("Not Run ... Skipped" in its summary) rather than passed.
include(GoogleTest)

# A fuzz build (MIMIC_FUZZ=ON) has the fuzz targets only (tests/fuzz/CMakeLists.txt).
if(MIMIC_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_library(mimic_test_support STATIC test_data.cpp test_calibrations.cpp)
target_link_libraries(mimic_test_support PUBLIC GTest::gtest mimic::core)
target_compile_definitions(mimic_test_support PRIVATE
  MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB MIMIC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(source ${MIMIC_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(module ${dir} NAME)
  set(target ${module}_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE mimic_test_support GTest::gtest_main GTest::gmock
    mimic::core mimic::frontend mimic::backend mimic::robot mimic_tools_common
    ${MIMIC_TOOL_LIBRARIES})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # GCC 12 under -fsanitize=address reports libstdc++'s own std::regex / std::function members
  # as maybe-uninitialized (a false positive in its headers; the release build keeps the error).
  # The tests that use std::regex (directly or through cpp-httplib):
  if(MIMIC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND
     name MATCHES "^(test_app_config|test_web_browser|test_web_operator)$")
    target_compile_options(${target} PRIVATE -Wno-error=maybe-uninitialized)
  endif()
  # The headless-Chromium test of the operator page carries the label `browser` instead (one
  # label: a list would be split into separate PROPERTIES arguments).
  set(labels "${module}")
  if(name STREQUAL "test_web_browser")
    set(labels browser)
  endif()
  gtest_discover_tests(${target}
    TEST_PREFIX "${module}."
    PROPERTIES LABELS "${labels}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60)
endforeach()

# The ROS bridge's test (tests/ros/CMakeLists.txt): only where the bridge is built.
if(MIMIC_WITH_ROS)
  add_subdirectory(ros)
endif()

# Each tests/<module>/bench_*.cpp is a Google Benchmark executable in build/bench/. They are
# not part of ctest: speed targets are measured by running them (docs/ records the figures).
file(GLOB MIMIC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/bench_*.cpp)
foreach(source ${MIMIC_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  get_filename_component(dir ${source} DIRECTORY)
  get_filename_component(module ${dir} NAME)
  set(target ${module}_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE mimic_test_support benchmark::benchmark_main
    mimic::core mimic::frontend mimic::backend mimic::robot mimic_tools_common
    ${MIMIC_TOOL_LIBRARIES})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
