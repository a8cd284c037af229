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
add_subdirectory(unit/fixed)
add_subdirectory(system)
add_subdirectory(bench)
