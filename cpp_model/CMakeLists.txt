# Float and fixed models, scenes, asset loaders, metrics: one library, sources globbed so
# units can be added without editing this file.
file(GLOB DMVR_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dmvr_model STATIC ${DMVR_MODEL_SOURCES})
target_include_directories(dmvr_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dmvr_model PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(dmvr_model PRIVATE DMVR_CONFIG_DIR="${CMAKE_SOURCE_DIR}/hdl/configs")
target_link_libraries(dmvr_model PUBLIC glm::glm nlohmann_json::nlohmann_json PkgConfig::OIIO)
