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
  // u, v, u·q and v·q of an interpolated sample: UNIT_BITS and one period more, since b's u is
  // unwrapped by ±1 towards a's.
  localparam int unsigned TEX_COORD_BITS /*verilator public*/ = 28;

  // A sample as the unit interpolates it (dmvr::FixedSample), the first field at the top.
  typedef struct packed {
    logic signed [TEX_COORD_BITS-1:0] v;
    logic signed [TEX_COORD_BITS-1:0] u;
    logic signed [HOMOG_BITS-1:0]     mw;  // H of Q over the base point's w
    logic signed [HOMOG_BITS-1:0]     mz;
    logic signed [HOMOG_BITS-1:0]     my;
    logic signed [HOMOG_BITS-1:0]     mx;
    logic signed [TEX_COORD_BITS-1:0] vq;
    logic signed [TEX_COORD_BITS-1:0] uq;
    logic signed [UNIT_BITS-1:0]      q;
    logic signed [UNIT_BITS-1:0]      z;
    logic signed [SCREEN_BITS-1:0]    sy;
    logic signed [SCREEN_BITS-1:0]    sx;
  } displace_sample_t;
  localparam int unsigned SAMPLE_BITS = 2 * SCREEN_BITS + 2 * UNIT_BITS + 4 * TEX_COORD_BITS +
                                        4 * HOMOG_BITS;

  // The unit's point stream (docs/interfaces.md §12.6): a point's role, as dmvr::ScanRole, and
  // an edge point's crossing, its row j or -1 - its column i.
  localparam int unsigned ROLE_BITS     = 3;
  localparam logic [2:0]  ROLE_VERTEX_T = 3'd0;
  localparam logic [2:0]  ROLE_VERTEX_M = 3'd1;
  localparam logic [2:0]  ROLE_VERTEX_B = 3'd2;
  localparam logic [2:0]  ROLE_EDGE_TB  = 3'd3;
  localparam logic [2:0]  ROLE_EDGE_TM  = 3'd4;
  localparam logic [2:0]  ROLE_EDGE_MB  = 3'd5;
  localparam logic [2:0]  ROLE_SPAN     = 3'd6;
  localparam int unsigned CROSSING_BITS = 15;
  // The lines a point lies on, for the emitter's corners: the edges, the rows by parity.
  localparam logic [4:0]  LINE_TB       = 5'd1;
  localparam logic [4:0]  LINE_TM       = 5'd2;
  localparam logic [4:0]  LINE_MB       = 5'd4;
  localparam logic [4:0]  LINE_EVEN_ROW = 5'd8;
  localparam logic [4:0]  LINE_ODD_ROW  = 5'd16;

  // A step of the control for the emitter (dmvr_displace_control to dmvr_displace_emitter), in
  // the order of the points it makes: take the next point of dmvr_displace_point, or put a
  // vertex the triangle already sent into a region, or end a region, or end the triangle.
  localparam logic [1:0]  STEP_POINT    = 2'd0;
  localparam logic [1:0]  STEP_VERTEX   = 2'd1;
  localparam logic [1:0]  STEP_REGION   = 2'd2;
  localparam logic [1:0]  STEP_TRIANGLE = 2'd3;
  // Where the point goes: the triangle's vertices (no region), the right side's points between
  // the region's rows, the left side's, the lower row's left end, right end, or its span.
  localparam logic [2:0]  PLACE_VERTEX  = 3'd0;
  localparam logic [2:0]  PLACE_RIGHT   = 3'd1;
  localparam logic [2:0]  PLACE_LEFT    = 3'd2;
  localparam logic [2:0]  PLACE_LOW_L   = 3'd3;
  localparam logic [2:0]  PLACE_LOW_R   = 3'd4;
  localparam logic [2:0]  PLACE_SPAN    = 3'd5;
  typedef struct packed {
    logic                            flip;      // the triangle's orientation is turned back
    logic [1:0]                      vertex;    // STEP_VERTEX: 0 T, 1 M, 2 B
    logic [4:0]                      lines;
    logic signed [CROSSING_BITS-1:0] crossing;  // STEP_POINT
    logic [ROLE_BITS-1:0]            role;      // STEP_POINT
    logic [2:0]                      place;
    logic [1:0]                      kind;
  } displace_step_t;
  localparam int unsigned STEP_BITS = 1 + 2 + 5 + CROSSING_BITS + ROLE_BITS + 3 + 2;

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

  // Pixel rows and columns, on the sub-pixel grid of SCREEN_FRAC_BITS: the centre of row or
  // column i, the first i whose centre lies strictly above lo (at least 0), and the last
  // strictly below hi (at most side - 1).
  function automatic logic signed [63:0] displace_centre(input logic signed [63:0] i);
    displace_centre = (i <<< SCREEN_FRAC_BITS) + (64'sd1 <<< (SCREEN_FRAC_BITS - 1));
  endfunction
  function automatic logic signed [63:0] displace_first_centre_above(
      input logic signed [63:0] lo);
    logic signed [63:0] i;
    i = ((lo - (64'sd1 <<< (SCREEN_FRAC_BITS - 1))) >>> SCREEN_FRAC_BITS) + 64'sd1;
    displace_first_centre_above = i < 0 ? 64'sd0 : i;
  endfunction
  function automatic logic signed [63:0] displace_last_centre_below(
      input logic signed [63:0] hi, input logic signed [63:0] side);
    logic signed [63:0] i;
    i = -(((64'sd1 <<< (SCREEN_FRAC_BITS - 1)) - hi) >>> SCREEN_FRAC_BITS) - 64'sd1;
    displace_last_centre_below = i > side - 1 ? side - 1 : i;
  endfunction

  // The periods b's u moves by to come within half a period of a's (a wrapping map): -1, 0, 1.
  function automatic logic signed [63:0] displace_unwrap_step(input logic signed [63:0] a_u,
                                                              input logic signed [63:0] b_u);
    displace_unwrap_step = b_u - a_u > (64'sd1 <<< (UNIT_FRAC_BITS - 1)) ? -64'sd1 :
                           b_u - a_u < -(64'sd1 <<< (UNIT_FRAC_BITS - 1)) ? 64'sd1 : 64'sd0;
  endfunction

endpackage

`default_nettype wire
