# libFuzzer targets (docs/testing.md "Fuzzing"), built with -DMIMIC_FUZZ=ON and clang. Each
# tests/fuzz/fuzz_NAME.cpp becomes build-fuzz/fuzz/fuzz_NAME, with its seed corpus in
# tests/fuzz/corpus/NAME/. ctest label `fuzz`: each target for 30 s from its seeds, new inputs
# going to a scratch corpus in the build folder (the repository's seeds stay as they are).
add_custom_target(mimic_fuzz)
# mimic_add_fuzz_target(NAME LIBRARIES... [SOURCES extra.cpp...]): only what the reader under
# test needs, so the small targets build (and can run) long before the whole project.
function(mimic_add_fuzz_target name)
  cmake_parse_arguments(FUZZ "" "" "LIBRARIES;SOURCES" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp ${FUZZ_SOURCES})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE ${FUZZ_LIBRARIES})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(mimic_fuzz ${target})
  set(scratch ${CMAKE_BINARY_DIR}/fuzz/corpus_${name})
  add_test(NAME fuzz.${name}
    COMMAND bash -c "mkdir -p '${scratch}' && '$<TARGET_FILE:${target}>' -max_total_time=30 \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${scratch}' \
      '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}'"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

mimic_add_fuzz_target(dataset_csv LIBRARIES mimic::core)
mimic_add_fuzz_target(trajectory LIBRARIES mimic::core)
mimic_add_fuzz_target(robot_protocol LIBRARIES mimic::robot)
# The parser alone: mimic_tools_common would bring the whole estimator along.
mimic_add_fuzz_target(inertial_line LIBRARIES mimic::core
  SOURCES ${PROJECT_SOURCE_DIR}/tools/common/inertial_line.cpp)
# The config layer with the loaders that need no estimator: the estimator's and the
# simulator's option loaders only call the same getters.
mimic_add_fuzz_target(config LIBRARIES mimic::robot
  SOURCES ${PROJECT_SOURCE_DIR}/tools/robot_sim/sim_options.cpp)
mimic_add_fuzz_target(run_folder LIBRARIES mimic::robot nlohmann_json::nlohmann_json
  SOURCES ${PROJECT_SOURCE_DIR}/tools/common/run_folder.cpp
          ${PROJECT_SOURCE_DIR}/tools/common/json_file.cpp
          ${PROJECT_SOURCE_DIR}/tools/common/smoother_csv.cpp
          ${PROJECT_SOURCE_DIR}/backend/smoother/consistency_monitor.cpp  # ToString(level)
          ${PROJECT_SOURCE_DIR}/backend/frame_result.cpp)
