// dmvr_displace_ops_tb: every operation of dmvr_displace_pkg on ports, so a test can compare
// each with its C++ twin on random and extreme operands.
//   Latency   : combinational (a test wrapper, not a unit)
//   Interfaces: a_i .. f_i operands; one output per operation
//   Model     : cpp_model/include/dmvr/fixed/displace_formats.h (the functions of the same names)
//   Test      : tests/unit/displace/test_dmvr_displace_pkg.cpp
`default_nettype none

module dmvr_displace_ops_tb (
  input  logic signed [63:0] a_i,
  input  logic signed [63:0] b_i,
  input  logic signed [63:0] c_i,
  input  logic signed [63:0] d_i,
  input  logic signed [63:0] e_i,
  input  logic signed [63:0] f_i,
  output logic signed [63:0] lerp_o,
  output logic signed [63:0] bilinear_o,
  output logic signed [63:0] component_o,
  output logic signed [63:0] tap_floor_o,
  output logic signed [63:0] tap_weight_o,
  output logic signed [63:0] centre_o,
  output logic signed [63:0] first_centre_above_o,
  output logic signed [63:0] last_centre_below_o,
  output logic signed [63:0] unwrap_step_o
);

  assign lerp_o       = dmvr_displace_pkg::displace_lerp(a_i, b_i, c_i);
  assign bilinear_o   = dmvr_displace_pkg::displace_bilinear(a_i, b_i, c_i, d_i, e_i, f_i);
  assign component_o  = dmvr_displace_pkg::displace_component(a_i, b_i, c_i);
  assign tap_floor_o  = dmvr_displace_pkg::displace_tap_floor(a_i, b_i);
  assign tap_weight_o = dmvr_displace_pkg::displace_tap_weight(a_i, b_i);
  assign centre_o             = dmvr_displace_pkg::displace_centre(a_i);
  assign first_centre_above_o = dmvr_displace_pkg::displace_first_centre_above(a_i);
  assign last_centre_below_o  = dmvr_displace_pkg::displace_last_centre_below(a_i, b_i);
  assign unwrap_step_o        = dmvr_displace_pkg::displace_unwrap_step(a_i, b_i);

endmodule

`default_nettype wire
