// dmvr_combine: the combiner: the sample colour paired with the TF opacity, modulated by the
// gradient magnitude (GMOD).
//   Latency   : 3 cycles in -> out (product | rounding shift and clamp | opacity product into
//               the output register), one beat per cycle
//   Interfaces: in_* colour, TF opacity, |g| and ctl (valid/ready), out_* the `shaded` beat
//               (valid/ready), gmod_* frame registers
//   Model     : cpp_model/include/dmvr/fixed/classify.h  dmvr::modulate_opacity(),
//               cpp_model/include/dmvr/fixed/illuminate.h  dmvr::combine()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_combine.cpp
// Purpose: docs/interfaces.md §8.5 (modulation) and §8.6 (combiner), with C = COLOR_BITS,
//   A = ALPHA_BITS, G = GRADIENT_BITS, W = WEIGHT_BITS, NF = NORMAL_FRAC.
//   in_data_i, LSB first: colour[3 x (C+1)] (r, g, b, u(C+1).C, passed on unchanged),
//   alpha[A+1] (the TF opacity u(A+1).A), magnitude[G+W+1] (|g| u(G+W+1).W from the surface
//   normal unit), ctl[3 + RayBits] (first, last, empty, ray: passed on unchanged).
//   out_data_o, LSB first: colour[3 x (C+1)], alpha[A+1], ctl[3 + RayBits].
//   Frame registers (constant during a frame): gmod_i (GMOD), gmod_lo_i (GMOD_LO u(G+W+3).W),
//   gmod_gain_i (GMOD_GAIN u20), gmod_shift_i (GMOD_SHIFT, 0..40).
//   alpha out = gmod_i ? asr_rnd(alpha * m, NF) : alpha, with
//   m = min(2^NF, max(0, asr_rnd((|g| - GMOD_LO) * GMOD_GAIN, GMOD_SHIFT))). Since the gain is
//   not negative, m = 0 whenever |g| <= GMOD_LO, so the datapath is unsigned throughout:
//   d = max(0, |g| - GMOD_LO), m = min(2^NF, (d * GAIN + rnd(SHIFT)) >> SHIFT).
// Flow control: one global enable, the output skid buffer's registered ready (also
// in_ready_o), moves every stage register, so in_ready_o, out_valid_o and out_data_o come
// from flops.
`default_nettype none

module dmvr_combine #(
  parameter  int unsigned RayBits  = 8,
  // Derived, do not override: the stream widths.
  localparam int unsigned C        = dmvr_fixed_pkg::COLOR_BITS,
  localparam int unsigned A        = dmvr_fixed_pkg::ALPHA_BITS,
  localparam int unsigned G        = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned W        = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned NF       = dmvr_fixed_pkg::NORMAL_FRAC,
  localparam int unsigned CtlWidth = 3 + RayBits,
  localparam int unsigned MagW     = G + W + 1,
  localparam int unsigned LoW      = G + W + 3,
  localparam int unsigned InWidth  = 3 * (C + 1) + (A + 1) + MagW + CtlWidth,
  localparam int unsigned OutWidth = 3 * (C + 1) + (A + 1) + CtlWidth
) (
  input  logic                clk_i,
  input  logic                rst_i,

  input  logic                gmod_i,
  input  logic [LoW-1:0]      gmod_lo_i,
  input  logic [19:0]         gmod_gain_i,
  input  logic [5:0]          gmod_shift_i,

  input  logic                in_valid_i,
  output logic                in_ready_o,
  input  logic [InWidth-1:0]  in_data_i,

  output logic                out_valid_o,
  input  logic                out_ready_i,
  output logic [OutWidth-1:0] out_data_o
);

  if (RayBits < 1) begin : g_bad_ray_bits
    $error("dmvr_combine: RayBits must be at least 1");
  end

  localparam int unsigned MaxShift = 40;               // GMOD_SHIFT's range, §8.1
  localparam int unsigned GainW    = 20;
  localparam int unsigned ProdW    = LoW + GainW;      // d * GAIN
  // (d * GAIN + 2^(SHIFT-1)): wide enough for the rounding constant at the largest shift.
  localparam int unsigned SumW     = ((ProdW > MaxShift) ? ProdW : MaxShift) + 1;
  localparam int unsigned ColW     = 3 * (C + 1);
  localparam int unsigned AlphaOff = ColW;
  localparam int unsigned MagOff   = AlphaOff + A + 1;
  localparam int unsigned CtlOff   = MagOff + MagW;
  localparam int unsigned PassW    = ColW + (A + 1);   // colour and alpha, carried along
  localparam int unsigned AmW      = (A + 1) + (NF + 1);  // alpha * m
  localparam logic [AmW-1:0] RndNf = AmW'(1) << (NF - 1);
  localparam logic [NF:0] MOne = (NF + 1)'(1) << NF;   // 1.0 in u(NF+1).NF

  logic en;
  logic skid_ready;
  assign en         = skid_ready;
  assign in_ready_o = en;

  logic [MagW-1:0] in_mag;
  assign in_mag = in_data_i[MagOff +: MagW];

  // ---- stage 1: d = max(0, |g| - LO), its product with GAIN ----
  logic [LoW-1:0]   d;
  logic [ProdW-1:0] prod_d;
  assign d      = (LoW'(in_mag) > gmod_lo_i) ? LoW'(in_mag) - gmod_lo_i : '0;
  assign prod_d = ProdW'(d) * ProdW'(gmod_gain_i);

  logic                s1_valid_q, s2_valid_q;
  logic [ProdW-1:0]    s1_prod_q;
  logic [PassW-1:0]    s1_pass_q, s2_pass_q;
  logic [CtlWidth-1:0] s1_ctl_q, s2_ctl_q;

  // ---- stage 2: m = min(2^NF, asr_rnd(prod, SHIFT)) ----
  logic [SumW-1:0] rnd, sum, shifted;
  logic [NF:0]     m_d, s2_m_q;
  assign rnd     = (gmod_shift_i == 6'd0) ? '0 : SumW'(1) << (gmod_shift_i - 6'd1);
  assign sum     = SumW'(s1_prod_q) + rnd;
  assign shifted = sum >> gmod_shift_i;
  assign m_d     = (shifted > SumW'(MOne)) ? MOne : shifted[NF:0];

  // ---- stage 3: asr_rnd(alpha * m, NF) into the output skid buffer ----
  logic [A:0]      s2_alpha;
  logic [AmW-1:0]  am;
  logic [A:0]      alpha_out;
  logic [OutWidth-1:0] out_d;
  assign s2_alpha  = s2_pass_q[AlphaOff +: A + 1];
  assign am        = AmW'(s2_alpha) * AmW'(s2_m_q) + RndNf;
  // alpha * m <= 2^A * 2^NF: the rounded result fits A + 1 bits.
  assign alpha_out = gmod_i ? am[NF +: A + 1] : s2_alpha;
  assign out_d     = {s2_ctl_q, alpha_out, s2_pass_q[0 +: ColW]};

  logic unused;
  assign unused = ^{am[AmW-1:NF+A+1], am[NF-1:0], shifted[SumW-1:NF+1]};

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
      s1_prod_q <= prod_d;
      s1_pass_q <= in_data_i[0 +: PassW];
      s1_ctl_q  <= in_data_i[CtlOff +: CtlWidth];
      s2_m_q    <= m_d;
      s2_pass_q <= s1_pass_q;
      s2_ctl_q  <= s1_ctl_q;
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
  ShiftRange: assert property (@(posedge clk_i) disable iff (rst_i)
                gmod_i |-> gmod_shift_i <= 6'(MaxShift));
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
