# mimic::robot — see ../docs/design.md ("Shape") for what lives here.
file(GLOB MIMIC_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mimic_robot ${MIMIC_ROBOT_SOURCES})
add_library(mimic::robot ALIAS mimic_robot)
target_link_libraries(mimic_robot PUBLIC mimic::core nlohmann_json::nlohmann_json)
