# Model tests: every file in tests/model is one GoogleTest executable's source.
file(GLOB DMVR_MODEL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
add_executable(dmvr_model_tests ${DMVR_MODEL_TEST_SOURCES})
target_link_libraries(dmvr_model_tests PRIVATE dmvr_model GTest::gtest_main)
target_compile_definitions(dmvr_model_tests PRIVATE
  DMVR_SHARED_DATA="${DMVR_SHARED_DATA}"
  DMVR_ASSETS="${CMAKE_SOURCE_DIR}/assets")
gtest_discover_tests(dmvr_model_tests NO_PRETTY_VALUES PROPERTIES TIMEOUT 300 LABELS model
  ENVIRONMENT "DMVR_DATA=${DMVR_SHARED_DATA}")

add_subdirectory(unit)
add_subdirectory(unit/displace)
add_subdirectory(unit/fixed)
add_subdirectory(unit/mem)
add_subdirectory(unit/raycast)
add_subdirectory(unit/skip)
add_subdirectory(system)
add_subdirectory(bench)

# The model tests once more with every model source under UndefinedBehaviorSanitizer (overflow,
# shifts, out-of-range conversions abort the test), so the fixed datapath's integer arithmetic
# is checked as well as its results. Only the fixed model's tests are registered from it.
get_target_property(DMVR_MODEL_SOURCE_LIST dmvr_model SOURCES)
add_library(dmvr_model_ubsan STATIC ${DMVR_MODEL_SOURCE_LIST})
target_include_directories(dmvr_model_ubsan PUBLIC ${CMAKE_SOURCE_DIR}/cpp_model/include)
target_compile_definitions(dmvr_model_ubsan PRIVATE
  DMVR_CONFIG_DIR="${DMVR_CONFIG_DIR}")
target_link_libraries(dmvr_model_ubsan PUBLIC glm::glm nlohmann_json::nlohmann_json
  PkgConfig::OIIO)
add_executable(dmvr_model_tests_ubsan ${DMVR_MODEL_TEST_SOURCES})
target_link_libraries(dmvr_model_tests_ubsan PRIVATE dmvr_model_ubsan GTest::gtest_main)
target_compile_definitions(dmvr_model_tests_ubsan PRIVATE
  DMVR_SHARED_DATA="${DMVR_SHARED_DATA}"
  DMVR_ASSETS="${CMAKE_SOURCE_DIR}/assets")
foreach(target dmvr_model_ubsan dmvr_model_tests_ubsan)
  target_compile_options(${target} PRIVATE -fsanitize=undefined -fno-sanitize-recover=all -O1)
  target_link_options(${target} PRIVATE -fsanitize=undefined)
endforeach()
gtest_discover_tests(dmvr_model_tests_ubsan NO_PRETTY_VALUES TEST_PREFIX ubsan.
  TEST_FILTER "*Fixed*:*Rsqrt*:*IntDiv*:*RayCaster*:*SampleAddress*:*Voxel*:*Interpolat*:*Classif*:*Illumin*:*Composit*:*Mip*"
  PROPERTIES TIMEOUT 300 LABELS model ENVIRONMENT "DMVR_DATA=${DMVR_SHARED_DATA}")
