cmake_minimum_required(VERSION 3.18)
project(mimic VERSION 0.1.0 LANGUAGES CXX)

# Release unless the caller asks for something else: the filter must run at camera rate.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MIMIC_WERROR "Treat compiler warnings as errors" ON)
add_compile_options(-Wall -Wextra)
if(MIMIC_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizers (docs/testing.md): MIMIC_SANITIZE=ON builds everything with AddressSanitizer and
# UndefinedBehaviorSanitizer (BUILD_TYPE=asan bash scripts/test.sh); MIMIC_FUZZ=ON, with clang,
# adds libFuzzer's coverage and builds only the fuzz targets of tests/fuzz/.
option(MIMIC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MIMIC_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; implies MIMIC_SANITIZE)" OFF)
if(MIMIC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MIMIC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(MIMIC_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link -O1)
endif()
if(MIMIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The ROS 1 bridge (docs/ros.md): mimic_ros_bridge and mimic_teleop --ros. Off by default, so
# neither the core nor the default build needs ROS; ON requires roscpp and the message packages
# (MIMIC_WITH_ROS=1 bash scripts/setup.sh installs them). catkin's CMake scripts, which the ROS
# packages' configs run, define BUILD_SHARED_LIBS ON when it is undefined: keep mimic's
# libraries static, as without ROS.
option(MIMIC_WITH_ROS "Build the ROS 1 bridge (ros/, tools/ros_bridge)" OFF)
if(MIMIC_WITH_ROS AND NOT DEFINED BUILD_SHARED_LIBS)
  set(BUILD_SHARED_LIBS OFF CACHE BOOL "Build shared libraries")
endif()

# Every dependency comes from a Debian package (scripts/setup.sh); nothing is downloaded here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio highgui)
find_package(Ceres 2.0 REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)  # core/yaml_tree.h: a YAML parser that bounds its depth
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# mimic_teleop --web's HTTP server (docs/operator-page.md): Debian's libcpp-httplib-dev, a compiled
# library whose pkg-config file carries the defines its header must be read with.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Sources include each other by folder: #include "core/rotation.h".
set(MIMIC_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(frontend)
add_subdirectory(backend)
add_subdirectory(robot)
add_subdirectory(tools)
if(MIMIC_WITH_ROS)
  add_subdirectory(ros)
endif()

enable_testing()
add_subdirectory(tests)
