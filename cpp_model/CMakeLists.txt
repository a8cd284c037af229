# Float and fixed models, scenes, asset loaders, metrics: one library, sources globbed so
# units can be added without editing this file. The fixed model's datapath (src/fixed) is
# compiled with -mgeneral-regs-only, so any floating point in it is a compile error.
file(GLOB DMVR_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB DMVR_FIXED_DATAPATH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/fixed/*.cpp)
set_source_files_properties(${DMVR_FIXED_DATAPATH_SOURCES} PROPERTIES
  COMPILE_OPTIONS -mgeneral-regs-only)
add_library(dmvr_model STATIC ${DMVR_MODEL_SOURCES} ${DMVR_FIXED_DATAPATH_SOURCES})
target_include_directories(dmvr_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dmvr_model PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(dmvr_model PRIVATE DMVR_CONFIG_DIR="${DMVR_CONFIG_DIR}")
target_link_libraries(dmvr_model PUBLIC glm::glm nlohmann_json::nlohmann_json PkgConfig::OIIO)
