// dmvr_sdram_pads: one SDRAM's bidirectional dq pins for an FPGA top level. The controllers
// (hdl/mem/dmvr_sdram_ctrl.sv, and dmvr_voxel_memory per memory) keep dq split into
// sd_dq_o / sd_dq_oe_o / sd_dq_i so that simulation needs no tristates (DESIGN §3); this wrapper
// joins them on the pins: connect core_dq_i to sd_dq_o, core_dq_oe_i to sd_dq_oe_o and
// core_dq_o to sd_dq_i. Yosys synth_xilinx (with its I/O pads) maps each bit to an IOBUF.
//   Latency   : combinational
//   Interfaces: core_* the controller's side, sd_dq_io the pins
//   Model     : none (a wire each way)
//   Test      : fpga/CMakeLists.txt lint_fpga_wrappers and synth_pads_dmvr_sdram_pads
`default_nettype none

module dmvr_sdram_pads #(
  parameter int unsigned DataBits = 32
) (
  input  logic [DataBits-1:0] core_dq_i,
  input  logic                core_dq_oe_i,
  output logic [DataBits-1:0] core_dq_o,
  inout  wire  [DataBits-1:0] sd_dq_io
);

  assign sd_dq_io  = core_dq_oe_i ? core_dq_i : {DataBits{1'bz}};
  assign core_dq_o = sd_dq_io;

endmodule

`default_nettype wire
