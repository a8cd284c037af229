add_executable(dmvr main.cpp models.cpp sweep.cpp svg_chart.cpp synth.cpp)
target_link_libraries(dmvr PRIVATE dmvr_model dmvr_rpu_sim dmvr_displace_sim CLI11::CLI11)
target_compile_options(dmvr PRIVATE -Wall -Wextra -Wpedantic)
# dmvr synth synthesises the RPU's sources of this tree with the packages this build generated.
string(JOIN "," rpu_hdl ${DMVR_RPU_HDL})
target_compile_definitions(dmvr PRIVATE DMVR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DMVR_BUILD_DIR="${CMAKE_BINARY_DIR}" DMVR_RPU_HDL="${rpu_hdl}")
