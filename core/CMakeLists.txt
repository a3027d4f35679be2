# mimic::core — math and shared types: rotations, cameras, time and samples, config, data I/O.
file(GLOB MIMIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mimic_core ${MIMIC_CORE_SOURCES})
add_library(mimic::core ALIAS mimic_core)
target_include_directories(mimic_core PUBLIC ${MIMIC_INCLUDE_ROOT})
target_link_libraries(mimic_core PUBLIC Eigen3::Eigen ${OpenCV_LIBS} glog::glog PRIVATE yaml-cpp)
target_include_directories(mimic_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
