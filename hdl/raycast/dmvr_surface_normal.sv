// dmvr_surface_normal: the unit normal against the interpolated gradient and the gradient
// magnitude, through the rsqrt of g2 = Σ g_i².
//   Latency   : 4 + dmvr_rsqrt's latency (3 + 3·NEWTON_STEPS) cycles in -> out: 13 by default,
//               10 in narrow (g2 | rsqrt | products | rounding shift | magnitude into the output
//               register), one beat per cycle
//   Interfaces: in_* gradient and side band (valid/ready), out_* g2, normal, magnitude and side
//               band (valid/ready), seed_* host write port of the rsqrt SEED table
//   Model     : cpp_model/include/dmvr/fixed/surface_normal.h  dmvr::surface_normal()
//               (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_surface_normal.cpp
// Purpose: docs/interfaces.md §8.6 with G = GRADIENT_BITS, W = WEIGHT_BITS, NF = NORMAL_FRAC,
//   R = RSQRT_FRAC, S = RSQRT_SEED_BITS, GW = G + W.
//   in_data_i, LSB first: gradient[3 x GW] (x, y, z, s(GW).W as interpolation delivers it),
//   then the side band [SideWidth] (passed through unchanged).
//   out_data_o, LSB first: g2[2·GW] (Σ g_i², exact, unsigned), n[3 x (NF+2)] (x, y, z,
//   s(NF+2).NF), magnitude[GW+1] (|g|, u(GW+1).W), side band.
//   seed_we_i, seed_addr_i, seed_data_i: the SEED table of the dmvr_rsqrt inside (§8.2; its
//   header gives the format), written between frames.
//   g2 = 0 gives n = 0 and magnitude 0. Otherwise (y, k) = rsqrt(g2),
//   n_i = -asr_rnd(g_i·y, R + k - NF) and magnitude = asr_rnd(-Σ g_i·n_i, NF).
//   Unsigned datapath (no signed products for the DSP mapping to get wrong): with P_i =
//   |g_i|·y and s = R + k - NF, n_i = -floor((P_i + 2^(s-1)) / 2^s) for g_i >= 0 and
//   n_i = floor((P_i + 2^(s-1) - 1) / 2^s) for g_i < 0 (asr_rnd of -P_i, negated; s = 0 adds
//   nothing), so n_i has the sign opposite to g_i and -Σ g_i·n_i = Σ |g_i|·|n_i|.
// The rsqrt is a fixed-latency pipeline on the same enable; the valid bit, the gradient, g2 and
//   the side band travel through its side band, so no latency is counted here.
// Flow control: one global enable, the output skid buffer's registered ready (also in_ready_o),
//   moves every stage register, those of the rsqrt included.
`default_nettype none

module dmvr_surface_normal #(
  parameter  int unsigned SideWidth    = 1,
  // Derived, do not override: the stream widths.
  localparam int unsigned G            = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned W            = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned NF           = dmvr_fixed_pkg::NORMAL_FRAC,
  localparam int unsigned R            = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S            = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned GW           = G + W,
  localparam int unsigned G2W          = 2 * GW,
  localparam int unsigned SeedAddrBits = $clog2(3 << (S - 2)),
  localparam int unsigned InWidth      = 3 * GW + SideWidth,
  localparam int unsigned OutWidth     = G2W + 3 * (NF + 2) + (GW + 1) + SideWidth
) (
  input  logic                    clk_i,
  input  logic                    rst_i,

  input  logic                    seed_we_i,
  input  logic [SeedAddrBits-1:0] seed_addr_i,
  input  logic [R:0]              seed_data_i,

  input  logic                    in_valid_i,
  output logic                    in_ready_o,
  input  logic [InWidth-1:0]      in_data_i,

  output logic                    out_valid_o,
  input  logic                    out_ready_i,
  output logic [OutWidth-1:0]     out_data_o
);

  if (SideWidth < 1) begin : g_bad_side_width
    $error("dmvr_surface_normal: SideWidth must be >= 1");
  end
  if (NF > R || NF < 1 || G2W > 64) begin : g_bad_formats
    $error("dmvr_surface_normal: needs 1 <= NORMAL_FRAC <= RSQRT_FRAC, 2(G+W) <= 64");
  end

  localparam int unsigned KBits = $clog2(G2W);       // dmvr_rsqrt's k_o
  localparam int unsigned PW    = GW + R;            // |g_i|·y
  localparam int unsigned SumW  = PW + 1;            // P_i + 2^(s-1)
  localparam int unsigned ShW   = KBits + 1 + $clog2(R + 1);  // s = R - NF + k
  localparam int unsigned NW    = NF + 2;
  localparam int unsigned MPW   = GW + NF + 1;       // |g_i|·|n_i|
  localparam int unsigned MSW   = MPW + 2;           // the sum of three, rounded
  localparam int unsigned RsSide = SideWidth + 3 * GW + G2W + 1;
  localparam logic [MSW-1:0] RndNf = MSW'(1) << (NF - 1);

  logic en;
  logic skid_ready;
  assign en         = skid_ready;
  assign in_ready_o = en;

  // ---- stage 0: |g_i|, g2 ----
  logic [3*GW-1:0] in_g;
  logic [G2W-1:0]  g2_d;
  logic [3*G2W-1:0] sq;
  assign in_g = in_data_i[0 +: 3 * GW];
  for (genvar i = 0; i < 3; i++) begin : g_sq
    logic [GW-1:0] gi, ga;
    assign gi = in_g[i * GW +: GW];
    assign ga = gi[GW-1] ? GW'(-gi) : gi;  // |g_i| <= 2^(GW-1) fits GW bits unsigned
    assign sq[i * G2W +: G2W] = G2W'(ga) * G2W'(ga);
  end
  // Each square is at most 2^(2GW-2): the sum fits 2GW bits.
  assign g2_d = sq[0 +: G2W] + sq[G2W +: G2W] + sq[2 * G2W +: G2W];

  logic                 s0_valid_q;
  logic [G2W-1:0]       s0_g2_q;
  logic [3*GW-1:0]      s0_g_q;
  logic [SideWidth-1:0] s0_side_q;

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s0_valid_q <= 1'b0;
    end else if (en) begin
      s0_valid_q <= in_valid_i;
    end
  end
  always_ff @(posedge clk_i) begin
    if (en) begin
      s0_g2_q   <= g2_d;
      s0_g_q    <= in_g;
      s0_side_q <= in_data_i[3 * GW +: SideWidth];
    end
  end

  // ---- the rsqrt, everything else in its side band ----
  logic [R-1:0]         y;
  logic [KBits-1:0]     k;
  logic [RsSide-1:0]    rs_side;
  logic                 r_valid;
  logic [G2W-1:0]       r_g2;
  logic [3*GW-1:0]      r_g;
  logic [SideWidth-1:0] r_side;

  dmvr_rsqrt #(
    .QBits    (G2W),
    .SideWidth(RsSide)
  ) u_rsqrt (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .seed_we_i  (seed_we_i),
    .seed_addr_i(seed_addr_i),
    .seed_data_i(seed_data_i),
    .en_i       (en),
    .q_i        (s0_g2_q),
    .side_i     ({s0_side_q, s0_g_q, s0_g2_q, s0_valid_q}),
    .y_o        (y),
    .k_o        (k),
    .side_o     (rs_side)
  );
  assign {r_side, r_g, r_g2, r_valid} = rs_side;

  // ---- stage 1: P_i = |g_i|·y ----
  logic                 s1_valid_q, s1_zero_q;
  logic [3*PW-1:0]      s1_p_q;
  logic [2:0]           s1_neg_q;
  logic [3*GW-1:0]      s1_ga_q;
  logic [KBits-1:0]     s1_k_q;
  logic [G2W-1:0]       s1_g2_q;
  logic [SideWidth-1:0] s1_side_q;

  for (genvar i = 0; i < 3; i++) begin : g_prod
    logic [GW-1:0] gi, ga;
    assign gi = r_g[i * GW +: GW];
    assign ga = gi[GW-1] ? GW'(-gi) : gi;
    always_ff @(posedge clk_i) begin
      if (en) begin
        s1_p_q[i * PW +: PW]  <= PW'(ga) * PW'(y);
        s1_neg_q[i]           <= gi[GW-1];
        s1_ga_q[i * GW +: GW] <= ga;
      end
    end
  end

  // ---- stage 2: n_i, rounded by the variable shift s = R - NF + k ----
  logic [ShW-1:0] sh;
  assign sh = ShW'(R - NF) + ShW'(s1_k_q);

  logic [3*NW-1:0]     n_d;
  logic [3*(NF+1)-1:0] na_d;
  for (genvar i = 0; i < 3; i++) begin : g_norm
    logic [SumW-1:0] rnd, sum, q;
    logic [NF:0]     na;
    assign rnd = (sh == '0) ? '0 : (SumW'(1) << (sh - 1'b1)) - SumW'(s1_neg_q[i]);
    assign sum = SumW'(s1_p_q[i * PW +: PW]) + rnd;
    assign q   = sum >> sh;
    // |n_i| <= 2^NF·(1 + the rsqrt's error) < 2^(NF+1): the upper bits are zero (asserted).
    assign na  = s1_zero_q ? '0 : q[NF:0];
    assign na_d[i * (NF + 1) +: NF + 1] = na;
    logic [NW-1:0] nn;
    assign nn = {1'b0, na};
    assign n_d[i * NW +: NW] = s1_neg_q[i] ? nn : -nn;
    logic unused_q;
    assign unused_q = ^q[SumW-1:NF+1];
`ifndef SYNTHESIS
    NormalRange: assert property (@(posedge clk_i) disable iff (rst_i)
                   s1_valid_q && !s1_zero_q |-> q[SumW-1:NF+1] == '0);
`endif
  end

  logic                 s2_valid_q;
  logic [3*NW-1:0]      s2_n_q;
  logic [3*(NF+1)-1:0]  s2_na_q;
  logic [3*GW-1:0]      s2_ga_q;
  logic [G2W-1:0]       s2_g2_q;
  logic [SideWidth-1:0] s2_side_q;

  // ---- stage 3: magnitude = asr_rnd(Σ |g_i|·|n_i|, NF), into the output skid buffer ----
  logic [MSW-1:0] msum;
  always_comb begin
    msum = RndNf;
    for (int i = 0; i < 3; i++) begin
      msum = msum + MSW'(MPW'(s2_ga_q[i * GW +: GW]) * MPW'(s2_na_q[i * (NF + 1) +: NF + 1]));
    end
  end
  logic [GW:0] mag;
  assign mag = msum[NF +: GW + 1];  // |g|·(1 + error) < 2^(GW+1) (asserted)
  logic unused_m;
  assign unused_m = ^{msum[MSW-1:NF+GW+1], msum[NF-1:0]};

  logic [OutWidth-1:0] out_d;
  assign out_d = {s2_side_q, mag, s2_n_q, s2_g2_q};

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s1_valid_q <= 1'b0;
      s2_valid_q <= 1'b0;
    end else if (en) begin
      s1_valid_q <= r_valid;
      s2_valid_q <= s1_valid_q;
    end
  end

  always_ff @(posedge clk_i) begin
    if (en) begin
      s1_zero_q <= (r_g2 == '0);
      s1_k_q    <= k;
      s1_g2_q   <= r_g2;
      s1_side_q <= r_side;
      s2_n_q    <= n_d;
      s2_na_q   <= na_d;
      s2_ga_q   <= s1_ga_q;
      s2_g2_q   <= s1_g2_q;
      s2_side_q <= s1_side_q;
    end
  end

  dmvr_skid_buffer #(
    .Width(OutWidth)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (s2_valid_q),
    .in_ready_o (skid_ready),
    .in_data_i  (out_d),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  MagnitudeRange: assert property (@(posedge clk_i) disable iff (rst_i)
                    s2_valid_q |-> msum[MSW-1:NF+GW+1] == '0);
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
