# Lint and synthesis checks (ctest labels "lint" and "synth"); resource reports go to
# <build>/fpga/reports/<unit>.<family>.stat.txt/.json. The helpers are in cmake/DmvrVerilate.cmake.
find_program(DMVR_VERILATOR verilator REQUIRED)

add_test(NAME lint_hdl
  COMMAND ${CMAKE_COMMAND} -DVERILATOR=${DMVR_VERILATOR} -DHDL_DIR=${CMAKE_SOURCE_DIR}/hdl
          -P ${CMAKE_SOURCE_DIR}/hdl/lint/lint_hdl.cmake)
add_test(NAME lint_hdl_style
  COMMAND ${CMAKE_COMMAND} -DVERILATOR=${DMVR_VERILATOR} -DHDL_DIR=${CMAKE_SOURCE_DIR}/hdl
          -DSTYLE=ON -P ${CMAKE_SOURCE_DIR}/hdl/lint/lint_hdl.cmake)
set_tests_properties(lint_hdl lint_hdl_style PROPERTIES TIMEOUT 300 LABELS lint)

# One synthesis per unit and family, at the unit's default parameters. Virtex (xcv) is the
# family of VIZARD II; Yosys 0.23 marks it EXPERIMENTAL (and warns that it infers no shift
# registers there), and maps RAM to RAMB4 block RAM, which cells_sim.v cannot simulate, so
# netlist runs use xc7 only.
dmvr_add_synth(dmvr_skid_buffer TOP dmvr_skid_buffer SOURCES hdl/common/dmvr_skid_buffer.sv)
dmvr_add_synth(dmvr_fifo_sync TOP dmvr_fifo_sync SOURCES hdl/common/dmvr_fifo_sync.sv)
dmvr_add_synth(dmvr_fifo_async TOP dmvr_fifo_async
  SOURCES hdl/common/dmvr_sync_2ff.sv hdl/common/dmvr_fifo_async.sv)

# dmvr_rpu, the ray processing unit: lint in every configuration (the smallest, narrow, and the
# largest, wide, among them; lint_hdl covers the default package), and synthesis for both
# families at the default widths.
list(TRANSFORM DMVR_RPU_HDL PREPEND ${CMAKE_SOURCE_DIR}/ OUTPUT_VARIABLE rpu_hdl_abs)
foreach(config IN LISTS DMVR_CONFIGS)
  dmvr_config_package(${config} rpu_lint_pkg)
  add_test(NAME lint_rpu_${config}
    COMMAND ${DMVR_VERILATOR} --lint-only -Wall ${CMAKE_SOURCE_DIR}/hdl/lint/verilator.vlt
            ${rpu_lint_pkg} ${rpu_hdl_abs} --top-module dmvr_rpu)
  set_tests_properties(lint_rpu_${config} PROPERTIES TIMEOUT 300 LABELS lint)
endforeach()
dmvr_add_synth(dmvr_rpu TOP dmvr_rpu SOURCES hdl/pkg/dmvr_fixed_pkg.sv ${DMVR_RPU_HDL})
# The longest tests (Virtex synthesis of the whole RPU takes minutes): ctest starts them first,
# so they overlap the rest of the suite, and gives them twice the usual time (xcv took 444 s of
# its 600 on an idle machine, more than 600 beside other jobs).
set_tests_properties(synth_xcv_dmvr_rpu synth_xc7_dmvr_rpu PROPERTIES COST 10000 TIMEOUT 1200)

# The wrappers for FPGA tops (fpga/xilinx): lint, and synthesis with I/O pads for both
# families, where every dq bit must become an IOBUF.
add_test(NAME lint_fpga_wrappers
  COMMAND ${DMVR_VERILATOR} --lint-only -Wall ${CMAKE_SOURCE_DIR}/hdl/lint/verilator.vlt
          ${CMAKE_SOURCE_DIR}/fpga/xilinx/dmvr_sdram_pads.sv --top-module dmvr_sdram_pads)
set_tests_properties(lint_fpga_wrappers PROPERTIES TIMEOUT 300 LABELS lint)
foreach(family xc7 xcv)
  set(script ${CMAKE_BINARY_DIR}/fpga/yosys/dmvr_sdram_pads.${family}.ys)
  file(WRITE ${script}
    "read_verilog -sv ${CMAKE_SOURCE_DIR}/fpga/xilinx/dmvr_sdram_pads.sv\n"
    "synth_xilinx -family ${family} -top dmvr_sdram_pads\n"
    "select -assert-count 32 t:IOBUF\n")
  add_test(NAME synth_pads_${family}_dmvr_sdram_pads COMMAND ${DMVR_YOSYS} -q -s ${script})
  set_tests_properties(synth_pads_${family}_dmvr_sdram_pads PROPERTIES TIMEOUT 300 LABELS synth)
endforeach()
