# System tests: the dmvr program on whole scenes and on bad input, run as a user runs it.
file(GLOB DMVR_SYSTEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dmvr_system_tests ${DMVR_SYSTEM_TEST_SOURCES})
# dmvr_rtl_rpu and dmvr_harness: test_rtl_registers.cpp drives the verilated dmvr_rpu directly.
target_link_libraries(dmvr_system_tests PRIVATE dmvr_model dmvr_rpu_sim dmvr_rtl_rpu dmvr_harness
  GTest::gtest_main)
target_compile_definitions(dmvr_system_tests PRIVATE
  DMVR_BIN="$<TARGET_FILE:dmvr>"
  DMVR_SHARED_DATA="${DMVR_SHARED_DATA}"
  DMVR_ASSETS="${CMAKE_SOURCE_DIR}/assets"
  DMVR_SCRIPTS="${CMAKE_SOURCE_DIR}/scripts")
add_dependencies(dmvr_system_tests dmvr)
# The SDRAM organisations' tests are the longest (cubic64's about 4.5 minutes): their cost makes
# ctest start them early, beside the rest, instead of last and alone.
gtest_discover_tests(dmvr_system_tests NO_PRETTY_VALUES TEST_FILTER "Organisations/RtlSdram.*"
  PROPERTIES TIMEOUT 600 LABELS system COST 5000)
gtest_discover_tests(dmvr_system_tests NO_PRETTY_VALUES TEST_FILTER "-Organisations/RtlSdram.*"
  PROPERTIES TIMEOUT 600 LABELS system)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vtk_check.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/vtk_check.cmake)
endif()
