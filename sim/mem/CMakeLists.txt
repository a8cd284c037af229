# dmvr_mem_sim: the simulated side of the voxel memory (DESIGN §3): the cycle-accurate SDRAM
# on its pins, with every timing and protocol rule checked.
add_library(dmvr_mem_sim STATIC src/sdram.cpp)
target_include_directories(dmvr_mem_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dmvr_mem_sim PUBLIC dmvr_harness)
target_compile_options(dmvr_mem_sim PRIVATE -Wall -Wextra -Wpedantic)

# dmvr_voxel_memory (hdl/mem): verilated with FST tracing in each organisation (cubic8, dimm4,
# cubic64, linear) for dmvr render --memory sdram and its unit test (which adds the netlists,
# tests/unit/mem).
set(DMVR_VOXEL_MEMORY_HDL hdl/pkg/dmvr_fixed_pkg.sv hdl/common/dmvr_skid_buffer.sv
  hdl/common/dmvr_fifo_sync.sv hdl/mem/dmvr_sdram_ctrl.sv hdl/mem/dmvr_voxel_memory.sv
  CACHE INTERNAL "sources of dmvr_voxel_memory")
dmvr_verilate(dmvr_rtl_voxel_memory TOP dmvr_voxel_memory PREFIX Vdmvr_voxel_memory TRACE
  PARAMS DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
dmvr_verilate(dmvr_rtl_voxel_memory TOP dmvr_voxel_memory PREFIX Vdmvr_voxel_memory_dimm4 TRACE
  PARAMS Organisation=1 DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
dmvr_verilate(dmvr_rtl_voxel_memory TOP dmvr_voxel_memory PREFIX Vdmvr_voxel_memory_cubic64 TRACE
  PARAMS Organisation=2 DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
dmvr_verilate(dmvr_rtl_voxel_memory TOP dmvr_voxel_memory PREFIX Vdmvr_voxel_memory_linear TRACE
  PARAMS Organisation=3 DimBits=12 SOURCES ${DMVR_VOXEL_MEMORY_HDL})
