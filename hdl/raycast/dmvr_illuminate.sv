// dmvr_illuminate: Phong illumination of the classified colour by the surface normal, with the
// per-frame LIGHT and HALF vectors, KA, KD, KS and the specular power table SPEC; or, in the
// reflectance-map variant, by the two lighting factors dmvr_reflectance_map looked up.
//   Latency   : 4 cycles in -> out (dot products | N.L, N.H and the SPEC read | specular
//               interpolation and diffuse factor | colour into the output register), one beat
//               per cycle
//   Interfaces: in_* TF colour, g2, normal, factors and side band (valid/ready), out_* sample
//               colour and side band (valid/ready), frame registers, spec_* host write port
//               of SPEC
//   Model     : cpp_model/include/dmvr/fixed/illuminate.h  dmvr::illuminate(), and with
//               REFL_MAP dmvr::light_colour() as dmvr::illuminate_mapped() uses it (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_illuminate.cpp
// Purpose: docs/interfaces.md §8.6 with C = COLOR_BITS, G = GRADIENT_BITS, W = WEIGHT_BITS,
//   NF = NORMAL_FRAC, P = SPEC_INDEX_BITS.
//   in_data_i, LSB first: colour[3 x (C+1)] (r, g, b, the TF colour u(C+1).C), g2[2(G+W)]
//   (Σ g_i², unsigned, 2W fraction bits), n[3 x (NF+2)] (x, y, z, s(NF+2).NF), the map's
//   factors diffuse[NF+2] (u(NF+2).NF) and specular[NF+1] (u(NF+1).NF; both don't care
//   without REFL_MAP), then the side band [SideWidth] (passed through unchanged).
//   out_data_o, LSB first: colour[3 x (C+1)] (the sample colour), side band.
//   Frame registers (constant during a frame): shade_i (SHADE), refl_map_i (REFL_MAP: the
//   factors instead of the normal; the normal is then don't care), light_i, half_i (3 x s(NF+2).NF
//   each, x LSB first), ka_i, kd_i, ks_i (u(NF+1).NF), grad_thresh2_i (GRAD_THRESH2 u64).
//   SPEC[2^P + 1] (u(NF+1).NF): written by spec_we_i / spec_addr_i [P+1] / spec_data_i [NF+1]
//   (one entry per edge, addresses above 2^P ignored), between frames.
//   Colour: SHADE = 0: the TF colour. g2 = 0 or g2 < GRAD_THRESH2 (ambient): per channel
//   min(2^C, asr_rnd(c·KA, NF)). Otherwise ndl = max(0, asr_rnd(N·LIGHT, NF)),
//   ndh = min(2^NF, max(0, asr_rnd(N·HALF, NF))), i = ndh >> (NF-P), f = ndh mod 2^(NF-P),
//   spec = SPEC[i] + asr_rnd((SPEC[i+1] - SPEC[i])·f, NF-P) (f = 0 at i = 2^P), computed
//   unsigned as asr_rnd(SPEC[i]·(2^(NF-P) - f) + SPEC[i+1]·f, NF-P) (the same value: SPEC[i] is
//   a multiple of 2^(NF-P) there); per channel min(2^C, asr_rnd(c·(KA + asr_rnd(KD·ndl, NF)),
//   NF) + asr_rnd(KS·spec, 2NF - C)). REFL_MAP (not ambient): diffuse and specular replace
//   KA + asr_rnd(KD·ndl, NF) and spec, and 2^NF replaces KS (light_colour(c, diffuse,
//   specular·2^NF)). Every input value of its format gives the model's result
//   (the intermediate widths hold the full ranges, not only those of unit vectors).
// SPEC is two banks, even and odd entries, so that SPEC[i] and SPEC[i+1] are read in one cycle
//   from one read port each (distributed RAM: Yosys 0.23 has no RAMB18E1 simulation model).
// Flow control: one global enable, the output skid buffer's registered ready (also in_ready_o),
//   moves every stage register and the SPEC read registers.
`default_nettype none

module dmvr_illuminate #(
  parameter  int unsigned SideWidth = 1,
  // Derived, do not override: the stream widths.
  localparam int unsigned C         = dmvr_fixed_pkg::COLOR_BITS,
  localparam int unsigned G         = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned W         = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned NF        = dmvr_fixed_pkg::NORMAL_FRAC,
  localparam int unsigned P         = dmvr_fixed_pkg::SPEC_INDEX_BITS,
  localparam int unsigned G2W       = 2 * (G + W),
  localparam int unsigned VecW      = 3 * (NF + 2),
  localparam int unsigned FacW      = (NF + 2) + (NF + 1),
  localparam int unsigned InWidth   = 3 * (C + 1) + G2W + VecW + FacW + SideWidth,
  localparam int unsigned OutWidth  = 3 * (C + 1) + SideWidth
) (
  input  logic                clk_i,
  input  logic                rst_i,

  input  logic                shade_i,
  input  logic                refl_map_i,
  input  logic [VecW-1:0]     light_i,
  input  logic [VecW-1:0]     half_i,
  input  logic [NF:0]         ka_i,
  input  logic [NF:0]         kd_i,
  input  logic [NF:0]         ks_i,
  input  logic [63:0]         grad_thresh2_i,

  input  logic                spec_we_i,
  input  logic [P:0]          spec_addr_i,
  input  logic [NF:0]         spec_data_i,

  input  logic                in_valid_i,
  output logic                in_ready_o,
  input  logic [InWidth-1:0]  in_data_i,

  output logic                out_valid_o,
  input  logic                out_ready_i,
  output logic [OutWidth-1:0] out_data_o
);

  if (SideWidth < 1) begin : g_bad_side_width
    $error("dmvr_illuminate: SideWidth must be >= 1");
  end
  if (P < 2 || P > NF || C > 2 * NF || NF < 2) begin : g_bad_formats
    $error("dmvr_illuminate: needs 2 <= SPEC_INDEX_BITS <= NORMAL_FRAC, COLOR_BITS <= 2*NF");
  end
  if (G2W > 64) begin : g_bad_g2
    $error("dmvr_illuminate: g2 must fit GRAD_THRESH2's 64 bits");
  end

  localparam int unsigned ColW   = 3 * (C + 1);
  localparam int unsigned G2Off  = ColW;
  localparam int unsigned NOff   = G2Off + G2W;
  localparam int unsigned FacOff = NOff + VecW;
  localparam int unsigned SideOff = FacOff + FacW;
  localparam int unsigned VW     = NF + 2;           // a vector component
  localparam int unsigned DPW    = 2 * VW;           // a component product
  localparam int unsigned DotW   = DPW + 2;          // the sum of three
  localparam int unsigned SH     = NF - P;           // fraction bits below the SPEC index
  localparam int unsigned NdlW   = DotW - NF;        // asr_rnd(dot, NF) >= 0 fits this
  localparam int unsigned KdW    = (NF + 1) + NdlW;  // KD·ndl
  localparam int unsigned DifW   = KdW - NF + 1;     // KA + asr_rnd(KD·ndl, NF)
  localparam int unsigned SpW    = (NF + 1) + SH + 1;  // SPEC[i]·(2^SH - f) + SPEC[i+1]·f
  localparam int unsigned KsW    = 2 * (NF + 1);     // KS·spec
  localparam int unsigned SpcW   = KsW - (2 * NF - C) + 1;  // asr_rnd(KS·spec, 2NF - C)
  localparam int unsigned CdW    = (C + 1) + DifW;   // c·diffuse
  localparam int unsigned LitW   = CdW - NF + 1;     // asr_rnd(c·diffuse, NF) + spec_c
  localparam int unsigned EvenEntries = (1 << (P - 1)) + 1;  // SPEC[0], SPEC[2], .. SPEC[2^P]
  localparam int unsigned OddEntries  = 1 << (P - 1);        // SPEC[1], .. SPEC[2^P - 1]
  localparam logic [LitW-1:0] COne = LitW'(1) << C;
  localparam logic signed [DotW-1:0] RndDot = DotW'(1) << (NF - 1);
  localparam logic signed [DotW-1:0] NdhMax = DotW'(1) << NF;

  logic en;
  logic skid_ready;
  assign en         = skid_ready;
  assign in_ready_o = en;

  // ---- SPEC, two banks ----
  (* ram_style = "distributed" *)
  logic [NF:0] spec_even [EvenEntries];
  (* ram_style = "distributed" *)
  logic [NF:0] spec_odd [OddEntries];
  always_ff @(posedge clk_i) begin
    if (spec_we_i && !spec_addr_i[0] && spec_addr_i[P:1] < P'(EvenEntries)) begin
      spec_even[spec_addr_i[P:1]] <= spec_data_i;
    end
    if (spec_we_i && spec_addr_i[0] && !spec_addr_i[P]) begin
      spec_odd[spec_addr_i[P-1:1]] <= spec_data_i;
    end
  end

  // ---- stage 1: component products, the ambient test ----
  logic [3*DPW-1:0]    s1_pl_q, s1_ph_q;
  logic                s1_valid_q, s1_amb_q;
  logic [ColW-1:0]     s1_col_q;
  logic [FacW-1:0]     s1_fac_q;
  logic [SideWidth-1:0] s1_side_q;
  logic [G2W-1:0]      in_g2;
  logic                amb_d;
  assign in_g2 = in_data_i[G2Off +: G2W];
  assign amb_d = (in_g2 == '0) || (64'(in_g2) < grad_thresh2_i);

  for (genvar i = 0; i < 3; i++) begin : g_dot
    logic signed [VW-1:0]  n, l, h;
    logic signed [DPW-1:0] pl, ph;
    assign n  = in_data_i[NOff + i * VW +: VW];
    assign l  = light_i[i * VW +: VW];
    assign h  = half_i[i * VW +: VW];
    assign pl = DPW'(n) * DPW'(l);
    assign ph = DPW'(n) * DPW'(h);
    always_ff @(posedge clk_i) begin
      if (en) begin
        s1_pl_q[i * DPW +: DPW] <= pl;
        s1_ph_q[i * DPW +: DPW] <= ph;
      end
    end
  end

  // ---- stage 2: ndl, ndh, the SPEC index and the two entries ----
  logic signed [DotW-1:0] dot_l, dot_h, rl, rh;
  logic [NdlW-1:0] ndl_d;
  logic [NF:0]     ndh_d;
  logic [P:0]      idx;
  assign dot_l = DotW'($signed(s1_pl_q[0 +: DPW])) + DotW'($signed(s1_pl_q[DPW +: DPW]))
               + DotW'($signed(s1_pl_q[2 * DPW +: DPW]));
  assign dot_h = DotW'($signed(s1_ph_q[0 +: DPW])) + DotW'($signed(s1_ph_q[DPW +: DPW]))
               + DotW'($signed(s1_ph_q[2 * DPW +: DPW]));
  assign rl    = (dot_l + RndDot) >>> NF;
  assign rh    = (dot_h + RndDot) >>> NF;
  assign ndl_d = rl[DotW-1] ? '0 : rl[NdlW-1:0];
  assign ndh_d = rh[DotW-1] ? '0 : (rh > NdhMax ? NdhMax[NF:0] : rh[NF:0]);
  assign idx   = ndh_d[NF -: P + 1];

  logic unused_r;
  assign unused_r = ^{rl[DotW-1:NdlW], rh[DotW-1:NF+1], idx_inc[0]};

  logic [P-1:0]        even_addr;
  logic [P-2:0]        odd_addr;
  logic [P:0]          idx_inc;
  assign idx_inc   = idx + 1'b1;
  assign even_addr = idx_inc[P:1];      // (i + 1) >> 1: SPEC[i] or SPEC[i+1], whichever is even
  assign odd_addr  = idx[P-1:1];        // i >> 1 (wraps at i = 2^P, where f = 0)

  logic                 s2_valid_q, s2_amb_q, s2_swap_q;
  logic [NdlW-1:0]      s2_ndl_q;
  logic [NF:0]          s2_even_q, s2_odd_q;
  logic [ColW-1:0]      s2_col_q;
  logic [FacW-1:0]      s2_fac_q;
  logic [SideWidth-1:0] s2_side_q;

  // ---- stage 3: spec, diffuse ----
  logic [NF:0] s0, s1;
  logic [SpW-1:0] sp;
  logic [NF:0] spec_d;
  assign s0 = s2_swap_q ? s2_odd_q : s2_even_q;
  assign s1 = s2_swap_q ? s2_even_q : s2_odd_q;

  logic [SH:0] s2_f_q;  // f, one bit wider so that SH = 0 needs no special case (f = 0 then)
  if (SH == 0) begin : g_no_frac
    assign sp     = SpW'(s0);
    assign spec_d = s0;
    logic unused_s1;
    assign unused_s1 = ^{s1, sp, s2_f_q};
  end else begin : g_frac
    localparam logic [SpW-1:0] FOne = SpW'(1) << SH;
    localparam logic [SpW-1:0] RndSh = SpW'(1) << (SH - 1);
    assign sp     = SpW'(s0) * (FOne - SpW'(s2_f_q)) + SpW'(s1) * SpW'(s2_f_q) + RndSh;
    // A convex combination of two u(NF+1) values: the rounded result fits NF + 1 bits.
    assign spec_d = sp[SH +: NF + 1];
    logic unused_sp;
    assign unused_sp = ^{sp[SpW-1:SH+NF+1], sp[SH-1:0]};
  end

  localparam logic [KdW-1:0] RndKd = KdW'(1) << (NF - 1);
  logic [KdW-1:0]  kd_ndl;
  logic [DifW-1:0] dif_d;
  assign kd_ndl = KdW'(kd_i) * KdW'(s2_ndl_q) + RndKd;
  // The map's factors: diffuse at [0 +: NF+2], specular above.
  logic [NF+1:0] map_dif;
  logic [NF:0]   map_spec;
  assign {map_spec, map_dif} = s2_fac_q;
  always_comb begin
    if (s2_amb_q) begin
      dif_d = DifW'(ka_i);
    end else if (refl_map_i) begin
      dif_d = DifW'(map_dif);
    end else begin
      dif_d = DifW'(ka_i) + DifW'(kd_ndl[KdW-1:NF]);
    end
  end

  logic unused_kd;
  assign unused_kd = ^kd_ndl[NF-1:0];

  logic                 s3_valid_q, s3_amb_q;
  logic [NF:0]          s3_spec_q;
  logic [DifW-1:0]      s3_dif_q;
  logic [ColW-1:0]      s3_col_q;
  logic [SideWidth-1:0] s3_side_q;

  // ---- stage 4: the colour, into the output skid buffer ----
  localparam logic [NF:0] KsOne = (NF + 1)'(1) << NF;
  logic [NF:0]     ks;
  logic [KsW-1:0]  ks_spec;
  logic [SpcW-1:0] spec_c;
  assign ks      = refl_map_i ? KsOne : ks_i;
  assign ks_spec = KsW'(ks) * KsW'(s3_spec_q);
  if (2 * NF == C) begin : g_spec_exact
    assign spec_c = s3_amb_q ? '0 : SpcW'(ks_spec);
  end else begin : g_spec_rnd
    localparam logic [KsW:0] RndKs = (KsW + 1)'(1) << (2 * NF - C - 1);
    logic [KsW:0] ks_rnd;
    assign ks_rnd = (KsW + 1)'(ks_spec) + RndKs;
    assign spec_c = s3_amb_q ? '0 : ks_rnd[2 * NF - C +: SpcW];
    logic unused_ks;
    assign unused_ks = ^ks_rnd[2 * NF - C - 1:0];
  end

  localparam logic [CdW-1:0] RndCd = CdW'(1) << (NF - 1);
  logic [ColW-1:0] lit;
  for (genvar i = 0; i < 3; i++) begin : g_col
    logic [C:0]      c;
    logic [CdW-1:0]  cd;
    logic [LitW-1:0] sum;
    assign c   = s3_col_q[i * (C + 1) +: C + 1];
    assign cd  = CdW'(c) * CdW'(s3_dif_q) + RndCd;
    assign sum = LitW'(cd[CdW-1:NF]) + LitW'(spec_c);
    assign lit[i * (C + 1) +: C + 1] = (sum > COne) ? COne[C:0] : sum[C:0];
    logic unused_cd;
    assign unused_cd = ^cd[NF-1:0];
  end

  logic [OutWidth-1:0] out_d;
  assign out_d = {s3_side_q, shade_i ? lit : s3_col_q};

  // ---- Registers ----
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s1_valid_q <= 1'b0;
      s2_valid_q <= 1'b0;
      s3_valid_q <= 1'b0;
    end else if (en) begin
      s1_valid_q <= in_valid_i;
      s2_valid_q <= s1_valid_q;
      s3_valid_q <= s2_valid_q;
    end
  end

  always_ff @(posedge clk_i) begin
    if (en) begin
      s1_amb_q  <= amb_d;
      s1_col_q  <= in_data_i[0 +: ColW];
      s1_fac_q  <= in_data_i[FacOff +: FacW];
      s1_side_q <= in_data_i[SideOff +: SideWidth];

      s2_amb_q  <= s1_amb_q;
      s2_ndl_q  <= ndl_d;
      s2_f_q    <= (SH + 1)'(ndh_d) & (((SH + 1)'(1) << SH) - 1'b1);
      s2_swap_q <= idx[0];
      s2_even_q <= spec_even[even_addr];
      s2_odd_q  <= spec_odd[odd_addr];
      s2_col_q  <= s1_col_q;
      s2_fac_q  <= s1_fac_q;
      s2_side_q <= s1_side_q;

      s3_amb_q  <= s2_amb_q;
      s3_spec_q <= refl_map_i ? map_spec : spec_d;
      s3_dif_q  <= dif_d;
      s3_col_q  <= s2_col_q;
      s3_side_q <= s2_side_q;
    end
  end

  dmvr_skid_buffer #(
    .Width(OutWidth)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (s3_valid_q),
    .in_ready_o (skid_ready),
    .in_data_i  (out_d),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
