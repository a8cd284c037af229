# RTL-vs-model unit tests, one executable per module (tests/unit/test_<module>.cpp).
# Verilated models are grouped by unit family into one library each, so the Verilator runtime
# is compiled once per family (see cmake/DmvrVerilate.cmake).

# DMVR_NETLIST_TESTS: also run each unit test on its Yosys xc7 netlist (needs Yosys at build).
option(DMVR_NETLIST_TESTS "run unit tests on Yosys netlists too" ON)

# ---- hdl/common: stream primitives ----
set(skid_src hdl/common/dmvr_skid_buffer.sv)
set(fifo_src hdl/common/dmvr_fifo_sync.sv)
set(afifo_src hdl/common/dmvr_sync_2ff.sv hdl/common/dmvr_fifo_async.sv)

# Parameter points: the narrowest/shallowest legal one and a typical one (and a deep FIFO).
dmvr_verilate(dmvr_rtl_common TOP dmvr_skid_buffer PREFIX Vdmvr_skid_buffer_w1 TRACE
  PARAMS Width=1 SOURCES ${skid_src})
dmvr_verilate(dmvr_rtl_common TOP dmvr_skid_buffer PREFIX Vdmvr_skid_buffer_w64 TRACE
  PARAMS Width=64 SOURCES ${skid_src})
dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_sync PREFIX Vdmvr_fifo_sync_w8_d2 TRACE
  PARAMS Width=8 Depth=2 SOURCES ${fifo_src})
dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_sync PREFIX Vdmvr_fifo_sync_w32_d16 TRACE
  PARAMS Width=32 Depth=16 SOURCES ${fifo_src})
dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_sync PREFIX Vdmvr_fifo_sync_w5_d64 TRACE
  PARAMS Width=5 Depth=64 SOURCES ${fifo_src})
dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_async PREFIX Vdmvr_fifo_async_w8_d2 TRACE
  PARAMS Width=8 Depth=2 SOURCES ${afifo_src})
dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_async PREFIX Vdmvr_fifo_async_w32_d16 TRACE
  PARAMS Width=32 Depth=16 SOURCES ${afifo_src})

set(netlist_def)
if(DMVR_NETLIST_TESTS)
  # What goes to the FPGA flow, at the typical parameter point.
  dmvr_verilate(dmvr_rtl_common TOP dmvr_skid_buffer PREFIX Vdmvr_skid_buffer_netlist
    NETLIST xc7 PARAMS Width=64 SOURCES ${skid_src})
  dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_sync PREFIX Vdmvr_fifo_sync_netlist
    NETLIST xc7 PARAMS Width=32 Depth=16 SOURCES ${fifo_src})
  dmvr_verilate(dmvr_rtl_common TOP dmvr_fifo_async PREFIX Vdmvr_fifo_async_netlist
    NETLIST xc7 PARAMS Width=32 Depth=16 SOURCES ${afifo_src})
  set(netlist_def DMVR_NETLIST)
endif()

dmvr_add_unit_test(dmvr_skid_buffer LIBRARIES dmvr_rtl_common DEFINITIONS ${netlist_def})
dmvr_add_unit_test(dmvr_fifo_sync LIBRARIES dmvr_rtl_common DEFINITIONS ${netlist_def})
dmvr_add_unit_test(dmvr_fifo_async LIBRARIES dmvr_rtl_common DEFINITIONS ${netlist_def})

# The harness's own checks: the scoreboard and watchdog do catch what they are for.
dmvr_add_unit_test(harness LIBRARIES dmvr_rtl_common DEFINITIONS ${netlist_def}
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_harness.cpp)
