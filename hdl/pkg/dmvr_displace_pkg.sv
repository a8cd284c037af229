// dmvr_displace_pkg: the fixed-point formats of the scan displacement unit and its
// combinational operations (docs/interfaces.md §12.5). Notation sW.F / uW.F as dmvr_fixed_pkg.
//   Model: cpp_model/include/dmvr/fixed/displace_formats.h (same names, same results)
//   Test : tests/unit/displace/test_dmvr_displace_pkg.cpp (constants and operations)
// The unit's dividers (edge and span parameter, texture coordinate, crossing position) are
// modules of their own; their C++ twins are displace_parameter, displace_divide and
// displace_round_quotient. Constants are repeated rather than read from dmvr_fixed_pkg:
// Yosys 0.23 cannot read a package constant from another package.
`default_nettype none

package dmvr_displace_pkg;

  localparam int unsigned SCREEN_FRAC_BITS /*verilator public*/ = 8;
  localparam int unsigned SCREEN_BITS /*verilator public*/ = 26;
  localparam int unsigned GUARD_PIXELS /*verilator public*/ = 65536;
  localparam int unsigned MAX_IMAGE_SIDE /*verilator public*/ = 8192;
  localparam int unsigned UNIT_FRAC_BITS /*verilator public*/ = 24;
  localparam int unsigned UNIT_BITS /*verilator public*/ = 27;
  localparam int unsigned HOMOG_XY_FRAC_BITS /*verilator public*/ = 12;
  localparam int unsigned HOMOG_BITS /*verilator public*/ = 36;
  localparam int unsigned LERP_BITS /*verilator public*/ = 24;
  localparam int unsigned TEXEL_BITS /*verilator public*/ = 16;
  localparam int unsigned BILINEAR_BITS /*verilator public*/ = 12;
  localparam int unsigned MAP_SIDE_BITS /*verilator public*/ = 14;

  // (a * b) / 2^sh rounded half up.
  function automatic logic signed [63:0] mul_rnd(input logic signed [63:0] a,
                                                 input logic signed [63:0] b,
                                                 input int unsigned sh);
    mul_rnd = (a * b + (64'sd1 <<< (sh - 1))) >>> sh;
  endfunction

  // a + (b - a)·t / 2^LERP_BITS, t in [0, 2^LERP_BITS]: an edge or span point's attribute.
  function automatic logic signed [63:0] displace_lerp(input logic signed [63:0] a,
                                                       input logic signed [63:0] b,
                                                       input logic signed [63:0] t);
    displace_lerp = a + mul_rnd(b - a, t, LERP_BITS);
  endfunction

  // Bilinear between four texels with weights of BILINEAR_BITS: top, bottom, then between.
  function automatic logic signed [63:0] displace_bilinear(input logic signed [63:0] t00,
                                                           input logic signed [63:0] t10,
                                                           input logic signed [63:0] t01,
                                                           input logic signed [63:0] t11,
                                                           input logic signed [63:0] wu,
                                                           input logic signed [63:0] wv);
    logic signed [63:0] top, bottom;
    top = t00 + mul_rnd(t10 - t00, wu, BILINEAR_BITS);
    bottom = t01 + mul_rnd(t11 - t01, wu, BILINEAR_BITS);
    displace_bilinear = top + mul_rnd(bottom - top, wv, BILINEAR_BITS);
  endfunction

  // base + d·(maximal - base), d the texel widened to 0..2^TEXEL_BITS (texel + texel >> 15).
  function automatic logic signed [63:0] displace_component(input logic signed [63:0] base,
                                                            input logic signed [63:0] maximal,
                                                            input logic signed [63:0] texel);
    displace_component = base + mul_rnd(maximal - base, texel + (texel >>> (TEXEL_BITS - 1)),
                                        TEXEL_BITS);
  endfunction

  // The first of a coordinate's two texels along an axis of `side` texels, unwrapped and
  // unclamped: floor(coordinate·side - 1/2), the coordinate sU.UNIT_FRAC_BITS.
  function automatic logic signed [63:0] displace_tap_floor(input logic signed [63:0] coordinate,
                                                            input logic signed [63:0] side);
    displace_tap_floor = (coordinate * side - (64'sd1 <<< (UNIT_FRAC_BITS - 1))) >>>
                         UNIT_FRAC_BITS;
  endfunction

  // The second texel's weight: the fraction of coordinate·side - 1/2, truncated to
  // BILINEAR_BITS.
  function automatic logic signed [63:0] displace_tap_weight(
      input logic signed [63:0] coordinate, input logic signed [63:0] side);
    logic signed [63:0] x;
    x = coordinate * side - (64'sd1 <<< (UNIT_FRAC_BITS - 1));
    displace_tap_weight = 64'((x & ((64'sd1 <<< UNIT_FRAC_BITS) - 64'sd1)) >>>
                              (UNIT_FRAC_BITS - BILINEAR_BITS));
  endfunction

endpackage

`default_nettype wire
