# dmvr_displace_sim: the `rtl` model of displacement scenes. dmvr_displace_scan (hdl/displace)
# is verilated with FST tracing into dmvr_rtl_displace_scan, with its default chains and with
# chains of 16 (for the unit test's overflow), and so is dmvr_displace_raster (the dual
# pipeline's raster unit); scan_driver.h drives them, for the program and the unit test alike.
set(DMVR_DISPLACE_SCAN_HDL hdl/pkg/dmvr_displace_pkg.sv hdl/common/dmvr_fifo_sync.sv
  hdl/common/dmvr_skid_buffer.sv hdl/displace/dmvr_displace_divider.sv
  hdl/displace/dmvr_displace_point.sv hdl/displace/dmvr_displace_edge_walker.sv
  hdl/displace/dmvr_displace_control.sv hdl/displace/dmvr_displace_emitter.sv
  hdl/displace/dmvr_displace_scan.sv CACHE INTERNAL "sources of dmvr_displace_scan")
dmvr_verilate(dmvr_rtl_displace_scan TOP dmvr_displace_scan PREFIX Vdmvr_displace_scan TRACE
  SOURCES ${DMVR_DISPLACE_SCAN_HDL})
dmvr_verilate(dmvr_rtl_displace_scan TOP dmvr_displace_scan PREFIX Vdmvr_displace_scan_small
  TRACE PARAMS ChainDepth=16 SOURCES ${DMVR_DISPLACE_SCAN_HDL})
dmvr_verilate(dmvr_rtl_displace_scan TOP dmvr_displace_raster PREFIX Vdmvr_displace_raster TRACE
  SOURCES ${DMVR_DISPLACE_SCAN_HDL} hdl/displace/dmvr_displace_raster.sv)

add_library(dmvr_displace_sim STATIC src/rtl_scan.cpp)
target_include_directories(dmvr_displace_sim PUBLIC include)
target_link_libraries(dmvr_displace_sim PUBLIC dmvr_model dmvr_harness
  PRIVATE dmvr_rtl_displace_scan)
target_compile_options(dmvr_displace_sim PRIVATE -Wall -Wextra -Wpedantic)
