# mimic's ROS 1 bridge (docs/ros.md), built only with -DMIMIC_WITH_ROS=ON (scripts/setup.sh
# does so with MIMIC_WITH_ROS=1, after installing the ROS packages). Nothing outside this folder
# and tools/ros_bridge needs ROS; mimic_teleop gets its --ros publisher from here.
# Some of the packages' CMake configs run catkin, whose Python modules (catkin_pkg) are Debian's:
# use Debian's python3, not another one first on PATH (pyenv, a venv).
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for catkin's CMake scripts")
endif()
set(MIMIC_ROS_PACKAGES roscpp tf2_ros geometry_msgs sensor_msgs nav_msgs diagnostic_msgs
  trajectory_msgs actionlib_msgs)
set(MIMIC_ROS_INCLUDE_DIRS "")
set(MIMIC_ROS_LIBRARIES "")
foreach(package ${MIMIC_ROS_PACKAGES})
  find_package(${package} CONFIG QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR "MIMIC_WITH_ROS=ON but the ROS 1 package '${package}' was not found: "
      "install the ROS packages with MIMIC_WITH_ROS=1 bash scripts/setup.sh (docs/ros.md)")
  endif()
  list(APPEND MIMIC_ROS_INCLUDE_DIRS ${${package}_INCLUDE_DIRS})
  list(APPEND MIMIC_ROS_LIBRARIES ${${package}_LIBRARIES})
endforeach()
message(STATUS "mimic: ROS 1 bridge on (roscpp ${roscpp_VERSION})")

file(GLOB MIMIC_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mimic_ros ${MIMIC_ROS_SOURCES})
# SYSTEM: the ROS headers' own warnings are not ours (-Werror).
target_include_directories(mimic_ros SYSTEM PUBLIC ${MIMIC_ROS_INCLUDE_DIRS})
target_link_libraries(mimic_ros PUBLIC mimic_tool_robot_sim mimic_tool_teleop ${MIMIC_ROS_LIBRARIES})

add_executable(mimic_ros_bridge ${PROJECT_SOURCE_DIR}/tools/ros_bridge/main.cpp)
target_link_libraries(mimic_ros_bridge PRIVATE mimic_ros)

# mimic_teleop --ros: the estimate publisher (without ROS the flag is refused, exit 2).
target_link_libraries(mimic_teleop PRIVATE mimic_ros)
target_compile_definitions(mimic_teleop PRIVATE MIMIC_WITH_ROS=1)
