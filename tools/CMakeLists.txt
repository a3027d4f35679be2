# mimic tools: the executables (build/bin/) and the code only they use.
# tools/common: what several tools share (loading the whole config, exit codes, flags).
# tools/<name>/: main.cpp becomes build/bin/mimic_<name>; the folder's other .cpp files form
# the library mimic_tool_<name>, so tests can exercise the tool's logic without a process.
file(GLOB MIMIC_TOOLS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(mimic_tools_common ${MIMIC_TOOLS_COMMON_SOURCES})
target_link_libraries(mimic_tools_common PUBLIC mimic::core mimic::frontend mimic::backend
  mimic::robot gflags glog::glog nlohmann_json::nlohmann_json)

set(MIMIC_TOOL_LIBRARIES "")
file(GLOB MIMIC_TOOL_MAINS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/main.cpp)
# mimic_ros_bridge needs ROS: ros/CMakeLists.txt builds it, with -DMIMIC_WITH_ROS=ON only.
list(FILTER MIMIC_TOOL_MAINS EXCLUDE REGEX "/ros_bridge/main\\.cpp$")
foreach(main ${MIMIC_TOOL_MAINS})
  get_filename_component(dir ${main} DIRECTORY)
  get_filename_component(name ${dir} NAME)
  file(GLOB tool_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  list(REMOVE_ITEM tool_sources ${main})
  add_executable(mimic_${name} ${main})
  if(tool_sources)
    add_library(mimic_tool_${name} ${tool_sources})
    target_link_libraries(mimic_tool_${name} PUBLIC mimic_tools_common)
    target_link_libraries(mimic_${name} PRIVATE mimic_tool_${name})
    list(APPEND MIMIC_TOOL_LIBRARIES mimic_tool_${name})
  else()
    target_link_libraries(mimic_${name} PRIVATE mimic_tools_common)
  endif()
endforeach()
set(MIMIC_TOOL_LIBRARIES ${MIMIC_TOOL_LIBRARIES} PARENT_SCOPE)
# mimic_teleop --web serves the operator page over HTTP.
if(TARGET mimic_tool_teleop)
  target_link_libraries(mimic_tool_teleop PUBLIC PkgConfig::CPP_HTTPLIB)
endif()
# mimic_robot_path plots with the report's canvas and reads the simulator's state log.
if(TARGET mimic_tool_robot_path)
  target_link_libraries(mimic_tool_robot_path PUBLIC mimic_tool_eval mimic_tool_robot_sim)
endif()
# mimic_eval --scenario casts the map's pixel rays in the simulator's scene.
if(TARGET mimic_tool_eval)
  target_link_libraries(mimic_tool_eval PUBLIC mimic_tool_simulate)
endif()
# mimic_refine reports the run before and after with mimic_eval's evaluation.
if(TARGET mimic_tool_refine)
  target_link_libraries(mimic_tool_refine PUBLIC mimic_tool_eval)
endif()
# mimic_montecarlo plots with the report's canvas.
if(TARGET mimic_tool_montecarlo)
  target_link_libraries(mimic_tool_montecarlo PUBLIC mimic_tool_eval)
endif()

# The Monte-Carlo benchmark's smoke run (docs/montecarlo.md): two short random scenes through
# scripts/montecarlo.sh with both configs, every run scored (about a minute, so it is not in
# the default run: without MIMIC_MONTECARLO_SMOKE=1 it reports itself skipped). Run it with
#   MIMIC_MONTECARLO_SMOKE=1 ctest --test-dir build -L montecarlo --output-on-failure
enable_testing()  # the root enables it after add_subdirectory(tools)
add_test(NAME montecarlo.smoke
  COMMAND bash -c "[ \"$MIMIC_MONTECARLO_SMOKE\" = 1 ] || exit 77
    out='${CMAKE_BINARY_DIR}/montecarlo_smoke' && rm -rf \"$out\" &&
    scripts/montecarlo.sh --seeds 1-2 --config configs/paper.yaml configs/sensor_spec.yaml \
      --ranges configs/scenarios/random_smoke.yaml --bin '${CMAKE_BINARY_DIR}/bin' --out \"$out\" &&
    test -s \"$out/map_error_cdf.png\" &&
    awk -F, 'NR > 1 && $2 ~ /^random_/ { rows++; if ($(NF-1) != \"\" || $7 == \"\" || $10 == \"\") bad++ }
      END { if (rows != 8 || bad) { print rows \" run rows, \" bad+0 \" failed or unscored\"; exit 1 } }' \
      \"$out/montecarlo.csv\""
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(montecarlo.smoke PROPERTIES LABELS montecarlo SKIP_RETURN_CODE 77 TIMEOUT 900)
