# mimic::frontend — see ../docs/design.md ("Shape") for what lives here.
file(GLOB MIMIC_FRONTEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mimic_frontend ${MIMIC_FRONTEND_SOURCES})
add_library(mimic::frontend ALIAS mimic_frontend)
target_link_libraries(mimic_frontend PUBLIC mimic::core)
