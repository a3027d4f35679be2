# mimic::backend — see ../docs/design.md ("Shape") for what lives here.
file(GLOB MIMIC_BACKEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/smoother/*.cpp)
add_library(mimic_backend ${MIMIC_BACKEND_SOURCES})
add_library(mimic::backend ALIAS mimic_backend)
target_link_libraries(mimic_backend PUBLIC mimic::frontend Ceres::ceres)
