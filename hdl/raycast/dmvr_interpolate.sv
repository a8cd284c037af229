// dmvr_interpolate: trilinear interpolation of the eight voxel words' fields (density, gx, gy, gz).
//   Latency   : 3 cycles in -> out (x stage | y stage | z stage + output register), one sample
//               per cycle
//   Interfaces: in_* weights, eight voxel words and side band (valid/ready),
//               out_* density, gradient and side band (valid/ready)
//   Model     : cpp_model/include/dmvr/fixed/interpolate.h  dmvr::interpolate()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_interpolate.cpp
// Purpose: docs/interfaces.md §8.4 with W = WEIGHT_BITS, D = DENSITY_BITS, G = GRADIENT_BITS.
//   in_data_i, LSB first: w_x, w_y, w_z (each u(W+1).W, in [0, 2^W]), the eight 32-bit voxel
//   words in the order dx + 2·dy + 4·dz (§8.4 layout; bits above D + 3G ignored), then the side
//   band [SideWidth] (ray, first, last: passed through unchanged).
//   out_data_o, LSB first: density u(D+W).W, gx, gy, gz s(G+W).W each, then the side band.
//   Per field, the x stage is exact: c = a·2^W + (b - a)·w_x (the model's a·(2^W - w) + b·w);
//   the y and z stages round half up: c = asr_rnd(c0·2^W + (c1 - c0)·w, W). Every stage is a
//   convex combination, so each result fits the field's width with W fraction bits.
// Flow control: one global enable. The z stage feeds a dmvr_skid_buffer whose output register is
// the unit's output; the x and y stage registers advance whenever that buffer can take a beat
// (its in_ready_o, a flop), which is also in_ready_o. So in_ready_o, out_valid_o and out_data_o
// come from flops, and a stall freezes the pipeline without losing or duplicating a beat.
`default_nettype none

module dmvr_interpolate #(
  parameter int unsigned SideWidth = 3,
  // Derived, do not override: the stream widths.
  localparam int unsigned W = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned D = dmvr_fixed_pkg::DENSITY_BITS,
  localparam int unsigned G = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned InWidth = 3 * (W + 1) + 8 * 32 + SideWidth,
  localparam int unsigned OutWidth = (D + W) + 3 * (G + W) + SideWidth
) (
  input  logic                clk_i,
  input  logic                rst_i,

  input  logic                in_valid_i,
  output logic                in_ready_o,
  input  logic [InWidth-1:0]  in_data_i,

  output logic                out_valid_o,
  input  logic                out_ready_i,
  output logic [OutWidth-1:0] out_data_o
);

  if (SideWidth < 1) begin : g_bad_side_width
    $error("dmvr_interpolate: SideWidth must be >= 1");
  end
  if (D + 3 * G > 32) begin : g_bad_voxel_word
    $error("dmvr_interpolate: DENSITY_BITS + 3*GRADIENT_BITS must fit the 32-bit voxel word");
  end

  // Field positions in the input and output beats.
  localparam int unsigned WgtWidth = W + 1;
  localparam int unsigned VoxOff = 3 * WgtWidth;
  localparam int unsigned InSideOff = VoxOff + 8 * 32;
  localparam int unsigned OutSideOff = (D + W) + 3 * (G + W);

  logic                 en;          // every stage register advances
  logic                 s1_valid_q, s2_valid_q;
  logic [WgtWidth-1:0]  s1_wy_q, s1_wz_q, s2_wz_q;
  logic [SideWidth-1:0] s1_side_q, s2_side_q;
  logic [OutWidth-1:0]  z_data;      // the z stage's result, into the output skid buffer
  logic                 skid_ready;

  assign en         = skid_ready;
  assign in_ready_o = en;

  logic [WgtWidth-1:0] in_wx, in_wy, in_wz;
  assign in_wx = in_data_i[0 +: WgtWidth];
  assign in_wy = in_data_i[WgtWidth +: WgtWidth];
  assign in_wz = in_data_i[2 * WgtWidth +: WgtWidth];

  // ---- Control and pass-through: valid flags reset, data not. ----
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s1_valid_q <= 1'b0;
      s2_valid_q <= 1'b0;
    end else if (en) begin
      s1_valid_q <= in_valid_i;
      s2_valid_q <= s1_valid_q;
    end
  end

  always_ff @(posedge clk_i) begin
    if (en) begin
      s1_wy_q   <= in_wy;
      s1_wz_q   <= in_wz;
      s1_side_q <= in_data_i[InSideOff +: SideWidth];
      s2_wz_q   <= s1_wz_q;
      s2_side_q <= s1_side_q;
    end
  end

  // ---- The four fields: f = 0 density, 1..3 gx, gy, gz. ----
  // Each blend is computed in the width of its result (XW for the x stage, YW before the
  // rounding shift of the y and z stages): the true value fits, so wrapping arithmetic in that
  // width is exact, and synthesis narrows the zero-extended multiplier operands.
  // The gradient fields enter offset by +2^(G-1) (their sign bit inverted: offset binary), so
  // that every field is non-negative; interpolation is affine and the y and z stages round
  // multiples of 2^W exactly, so the result is offset by exactly 2^(G-1)·2^W, which inverting
  // its top bit removes. Bit-exact either way; non-negative operands keep the adders that
  // synthesis packs into DSP48E1 post-adders free of sign handling (with signed gradient
  // operands, the Yosys 0.23 xc7 netlist gave wrong gradients while the RTL was right).
  for (genvar f = 0; f < 4; f++) begin : g_field
    // FB: the field's bits; VW: the (offset) field as a signed value, zero-extended by one bit;
    // XW: a stage result, the field with W fraction bits; YW: a blend with 2W fraction bits.
    localparam int unsigned FB = (f == 0) ? D : G;
    localparam int unsigned VW = FB + 1;
    localparam int unsigned XW = VW + W;
    localparam int unsigned YW = XW + W;
    localparam int unsigned FieldOff = (f == 0) ? 0 : D + (f - 1) * G;
    localparam int unsigned OutOff = (f == 0) ? 0 : (D + W) + (f - 1) * (G + W);
    // 2^(W-1): the rounding constant of asr_rnd(., W).
    localparam logic signed [YW-1:0] Half = {{(YW - 1){1'b0}}, 1'b1} <<< (W - 1);

    // Unpack: the field of each of the eight words.
    logic [8*VW-1:0] v;
    for (genvar i = 0; i < 8; i++) begin : g_unpack
      logic [FB-1:0] field;
      assign field = in_data_i[VoxOff + 32 * i + FieldOff +: FB];
      if (f == 0) begin : g_density
        assign v[i*VW +: VW] = {1'b0, field};
      end else begin : g_gradient
        assign v[i*VW +: VW] = {1'b0, ~field[FB-1], field[FB-2:0]};
      end
    end

    // x stage, exact: pairs (dx = 0, 1) at (dy, dz) = (0,0), (1,0), (0,1), (1,1).
    logic [4*XW-1:0] x_d, x_q;
    logic signed [XW-1:0] wx;
    assign wx = {{(VW - 1){1'b0}}, in_wx};
    for (genvar j = 0; j < 4; j++) begin : g_x
      logic [VW-1:0] a, b;
      logic signed [XW-1:0] a_e, b_e;
      assign a   = v[(2*j)*VW +: VW];
      assign b   = v[(2*j+1)*VW +: VW];
      assign a_e = {{W{a[VW-1]}}, a};
      assign b_e = {{W{b[VW-1]}}, b};
      assign x_d[j*XW +: XW] = (a_e <<< W) + (b_e - a_e) * wx;
    end

    // y stage: (0,0)-(1,0) at dz = 0 and (0,1)-(1,1) at dz = 1, rounded to W fraction bits.
    logic [2*XW-1:0] y_d, y_q;
    logic signed [YW-1:0] wy;
    assign wy = {{(YW - W - 1){1'b0}}, s1_wy_q};
    for (genvar j = 0; j < 2; j++) begin : g_y
      logic [XW-1:0] c0, c1;
      logic signed [YW-1:0] c0_e, c1_e, sum;
      logic unused_frac;
      assign c0   = x_q[(2*j)*XW +: XW];
      assign c1   = x_q[(2*j+1)*XW +: XW];
      assign c0_e = {{W{c0[XW-1]}}, c0};
      assign c1_e = {{W{c1[XW-1]}}, c1};
      assign sum  = (c0_e <<< W) + (c1_e - c0_e) * wy + Half;
      assign y_d[j*XW +: XW] = sum[W +: XW];
      assign unused_frac = ^sum[W-1:0];  // rounded away
    end

    // z stage, rounded; its result goes straight into the output skid buffer.
    logic [XW-1:0] z_c0, z_c1;
    logic signed [YW-1:0] z_c0_e, z_c1_e, z_sum, wz;
    logic unused_z;
    assign wz     = {{(YW - W - 1){1'b0}}, s2_wz_q};
    assign z_c0   = y_q[0 +: XW];
    assign z_c1   = y_q[XW +: XW];
    assign z_c0_e = {{W{z_c0[XW-1]}}, z_c0};
    assign z_c1_e = {{W{z_c1[XW-1]}}, z_c1};
    assign z_sum  = (z_c0_e <<< W) + (z_c1_e - z_c0_e) * wz + Half;
    // The result z_sum[W +: XW] is non-negative: its sign bit z_sum[YW-1] is dropped.
    assign unused_z = ^{z_sum[YW-1], z_sum[W-1:0]};
    if (f == 0) begin : g_density_out
      assign z_data[OutOff +: D + W] = z_sum[W +: D + W];  // u(D).W
    end else begin : g_gradient_out
      // s(G).W: the offset removed (top bit inverted).
      assign z_data[OutOff +: G + W] = {~z_sum[YW-2], z_sum[W +: G + W - 1]};
    end

    always_ff @(posedge clk_i) begin
      if (en) begin
        x_q <= x_d;
        y_q <= y_d;
      end
    end
  end

  assign z_data[OutSideOff +: SideWidth] = s2_side_q;

  dmvr_skid_buffer #(
    .Width(OutWidth)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (s2_valid_q),
    .in_ready_o (skid_ready),
    .in_data_i  (z_data),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  // The model accepts weights in [0, 2^W]; beyond that a stage could leave its width.
  localparam logic [WgtWidth-1:0] WeightOne = {1'b1, {W{1'b0}}};
  WeightRange: assert property (@(posedge clk_i) disable iff (rst_i)
                 in_valid_i |-> in_wx <= WeightOne && in_wy <= WeightOne && in_wz <= WeightOne);
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
