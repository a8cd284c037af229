# dmvr_displace_pkg: its constants against displace_formats.h, its operations against their C++
# twins.
dmvr_verilate(dmvr_rtl_displace TOP dmvr_displace_ops_tb PREFIX Vdmvr_displace_ops
  SOURCES hdl/pkg/dmvr_displace_pkg.sv tests/unit/displace/dmvr_displace_ops_tb.sv)
dmvr_add_unit_test(dmvr_displace_pkg LIBRARIES dmvr_rtl_displace
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_dmvr_displace_pkg.cpp)
