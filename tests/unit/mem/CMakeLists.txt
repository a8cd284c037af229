# The voxel memory (hdl/mem and sim/mem): the simulated SDRAM's own checks first, the RTL
# controllers against it.
dmvr_add_unit_test(sdram LIBRARIES dmvr_mem_sim
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_sdram.cpp)

# dmvr_sdram_ctrl: a memory of cubic8 (32-bit words, x8 chips in fours) and a DIMM of dimm4
# (64-bit words), the Yosys xc7 netlist of the first, synthesis for xc7 and xcv.
set(sdram_ctrl_src hdl/common/dmvr_skid_buffer.sv hdl/common/dmvr_fifo_sync.sv
  hdl/mem/dmvr_sdram_ctrl.sv)
dmvr_verilate(dmvr_rtl_mem TOP dmvr_sdram_ctrl PREFIX Vdmvr_sdram_ctrl_d32 TRACE
  PARAMS DataBits=32 SOURCES ${sdram_ctrl_src})
dmvr_verilate(dmvr_rtl_mem TOP dmvr_sdram_ctrl PREFIX Vdmvr_sdram_ctrl_d64 TRACE
  PARAMS DataBits=64 SOURCES ${sdram_ctrl_src})
set(sdram_ctrl_defs)
if(DMVR_NETLIST_TESTS)
  dmvr_verilate(dmvr_rtl_mem TOP dmvr_sdram_ctrl PREFIX Vdmvr_sdram_ctrl_netlist NETLIST xc7
    PARAMS DataBits=32 SOURCES ${sdram_ctrl_src})
  set(sdram_ctrl_defs DMVR_NETLIST)
endif()
dmvr_add_unit_test(dmvr_sdram_ctrl LIBRARIES dmvr_rtl_mem dmvr_mem_sim
  DEFINITIONS ${sdram_ctrl_defs} TIMEOUT 600
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_dmvr_sdram_ctrl.cpp)
target_include_directories(test_dmvr_sdram_ctrl PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
dmvr_add_synth(dmvr_sdram_ctrl TOP dmvr_sdram_ctrl PARAMS DataBits=32 SOURCES ${sdram_ctrl_src})

# dmvr_voxel_memory: cubic8 (eight controllers), dimm4 (four, 64 bits), cubic64 (64) and the
# linear baseline (eight), verilated in sim/mem for the dmvr program too; the Yosys xc7 netlists
# of cubic8 and dimm4 (cubic64's and the linear baseline's, the largest, would cost CI more than
# they add: the same RTL but for the organisation's address and lane logic), and the synthesis
# for xc7 of all but cubic64 (cubic8, the RPU's, for xcv too: the other two's Virtex figures are
# in docs/memory.md, and each took CI a minute).
set(voxel_memory_defs)
set(voxel_memory_libs dmvr_rtl_voxel_memory)
if(DMVR_NETLIST_TESTS)
  dmvr_verilate(dmvr_rtl_mem TOP dmvr_voxel_memory PREFIX Vdmvr_voxel_memory_netlist
    NETLIST xc7 PARAMS DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
  dmvr_verilate(dmvr_rtl_mem TOP dmvr_voxel_memory PREFIX Vdmvr_voxel_memory_dimm4_netlist
    NETLIST xc7 PARAMS Organisation=1 DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
  set(voxel_memory_defs DMVR_NETLIST)
  list(APPEND voxel_memory_libs dmvr_rtl_mem)
endif()
dmvr_add_unit_test(dmvr_voxel_memory LIBRARIES ${voxel_memory_libs} dmvr_mem_sim
  DEFINITIONS ${voxel_memory_defs} TIMEOUT 600
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_dmvr_voxel_memory.cpp)
target_include_directories(test_dmvr_voxel_memory PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
dmvr_add_synth(dmvr_voxel_memory TOP dmvr_voxel_memory PARAMS DimBits=12
  SOURCES ${DMVR_VOXEL_MEMORY_HDL})
dmvr_add_synth(dmvr_voxel_memory_dimm4 TOP dmvr_voxel_memory PARAMS Organisation=1 DimBits=12
  FAMILIES xc7 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
dmvr_add_synth(dmvr_voxel_memory_linear TOP dmvr_voxel_memory PARAMS Organisation=3 DimBits=12
  FAMILIES xc7 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
# cubic64 has eight times cubic8's logic: its synthesis takes 8 minutes and 1.9 GB per family, so
# it runs only when asked for (docs/memory.md has its figures), and its netlist not at all.
option(DMVR_SYNTH_CUBIC64 "also synthesise dmvr_voxel_memory in cubic64 (ctest -L synth)" OFF)
if(DMVR_SYNTH_CUBIC64)
  dmvr_add_synth(dmvr_voxel_memory_cubic64 TOP dmvr_voxel_memory PARAMS Organisation=2
    DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
endif()
