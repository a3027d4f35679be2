# The ROS bridge's test (label `ros`; docs/ros.md): only with -DMIMIC_WITH_ROS=ON. It starts
# its own roscore on a free port, replays paper_robot through mimic_ros_bridge and
# mimic_teleop --ros, records the topics with ros_topic_recorder and checks them against the
# run folder (commands.csv, trajectory.tum).
add_executable(ros_topic_recorder ros_topic_recorder.cpp)
target_link_libraries(ros_topic_recorder PRIVATE mimic_ros)
set_target_properties(ros_topic_recorder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

add_test(NAME ros.bridge
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros_bridge_test.sh ${CMAKE_BINARY_DIR}/bin
    $<TARGET_FILE:ros_topic_recorder> ${CMAKE_BINARY_DIR}/ros_bridge_test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ros.bridge PROPERTIES LABELS ros TIMEOUT 300)

# The pure parts: the frame change and the options.
add_executable(ros_units_test ros_units_test.cpp)
target_link_libraries(ros_units_test PRIVATE mimic_ros mimic_test_support GTest::gtest_main)
set_target_properties(ros_units_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
gtest_discover_tests(ros_units_test TEST_PREFIX "ros." PROPERTIES LABELS ros
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
