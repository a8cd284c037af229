// dmvr_fixed_ops_tb: every operation of dmvr_fixed_pkg on ports, so a test can compare each
// with its C++ twin on random and extreme operands, for each configuration's package.
//   Latency   : combinational (a test wrapper, not a unit)
//   Interfaces: a_i, b_i operands; sh_i shift; bits_i width; one output per operation
//   Model     : cpp_model/include/dmvr/fixed_ops.h  (the functions of the same names)
//   Test      : tests/unit/fixed/test_dmvr_fixed_pkg.cpp
`default_nettype none

module dmvr_fixed_ops_tb (
  input  logic signed [63:0] a_i,
  input  logic signed [63:0] b_i,
  input  logic        [5:0]  sh_i,
  input  logic        [5:0]  bits_i,
  output logic signed [63:0] asr_rnd_o,
  output logic signed [63:0] asr_trn_o,
  output logic signed [63:0] sat_u_o,
  output logic signed [63:0] sat_s_o,
  output logic signed [63:0] mul_rnd_o,
  output logic signed [63:0] mul_rnd_sat_u_o
);

  assign asr_rnd_o       = dmvr_fixed_pkg::asr_rnd(a_i, 32'(sh_i));
  assign asr_trn_o       = dmvr_fixed_pkg::asr_trn(a_i, 32'(sh_i));
  assign sat_u_o         = dmvr_fixed_pkg::sat_u(a_i, 32'(bits_i));
  assign sat_s_o         = dmvr_fixed_pkg::sat_s(a_i, 32'(bits_i));
  assign mul_rnd_o       = dmvr_fixed_pkg::mul_rnd(a_i, b_i, 32'(sh_i));
  assign mul_rnd_sat_u_o = dmvr_fixed_pkg::mul_rnd_sat_u(a_i, b_i, 32'(sh_i), 32'(bits_i));

endmodule

`default_nettype wire
