// dmvr_ray_caster: walks a frame's pixels in raster order and issues each ray's lattice samples.
//   Latency   : start -> first beat about 2·P + 3·NEWTON_STEPS + 17 cycles (87 by default); then
//               one sample per clock while smp_ready_i is high and set-up keeps up (one ray
//               per 13 + 3·NEWTON_STEPS + P cycles, see Structure)
//   Interfaces: frame registers (plain inputs, constant during a frame), seed_* host table
//               write (to dmvr_rsqrt), start_i/busy_o, smp_* sample stream (valid/ready),
//               stop_* and skip_* pulses from later units (no ready), rays_o
//   Model     : cpp_model/include/dmvr/fixed/ray_caster.h  dmvr::cast_ray(),
//               dmvr::sample_position()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_ray_caster.cpp
// Purpose: docs/interfaces.md §8.2 (F = POS_FRAC, U = DIR_FRAC, R = RSQRT_FRAC; P = POS_INT + F,
//   PX = DIM_BITS + F, DW = U + 3).
// Ports:
//   width_i, height_i [13]: 1..8191 pixels. vol_dim_i [3 × (DIM_BITS+1)]: n_x, n_y, n_z
//   (registered: a change applies from the next cycle).
//   org_00_i, org_du_i, org_dv_i [3 × P] s(P).F; dir_00_i, dir_du_i, dir_dv_i [3 × DW] s(DW).U;
//   step_scale_i [3 × (F+5)] u(F+5).F. Every vector LSB first (x, y, z). The host keeps every
//   pixel's origin in s(P) and direction in s(DW) (they are affine in px, py: the four corner
//   pixels decide); the caster forms them by exact incremental additions in those widths.
//   seed_we_i, seed_addr_i, seed_data_i: dmvr_rsqrt's SEED write port.
//   start_i: a one-cycle pulse starts a frame (ignored while busy_o). busy_o: high from the
//   start until the frame's last beat has left (smp_valid_o && smp_ready_i).
//   smp_data_o, LSB first: pos x, y, z [PX each, unsigned, 0 <= p_i <= (n_i - 1)·2^F], then
//   ctl [3 + RayBits]: first, last, empty, ray (the pixel index py·width + px mod 2^RayBits).
//   A ray that misses the box is one beat with first = last = empty = 1 (pos don't care).
//   stop_i, stop_ray_i: if ray stop_ray_i is the ray being issued and its last beat has not
//   been issued (a beat in the output register counts as issued), its next issued beat (the
//   one after the beat presented now, if any) carries last = 1, at the next lattice position;
//   then the caster moves on. Otherwise ignored.
//   skip_valid_i, skip_ray_i, skip_count_i [CountBits = P]: if ray skip_ray_i is the ray being
//   issued, its last beat has not been issued and no stop is pending for it, its next issued
//   beat moves from lattice index k to min(k + count, k_last) (p += m·step, exact, computed by
//   a P-cycle shift-and-add during which the ray issues nothing; skips arriving meanwhile
//   add up). Clamping at k_last keeps every ray ending in exactly one `last` beat: a skip past
//   the end yields the ray's last lattice sample with last = 1. Ignored for other rays and for
//   empty rays.
//   rays_o [32]: rays whose first (or empty) beat has been issued this frame; 0 at start_i.
// Widths (documented bounds): |d_i| <= 2^(U+2) so q = d·d < 2^(2·DW) (QBits = 2·DW); u_i is
//   kept as sign and R+2 magnitude bits, the step as sign and F+7 bits (|u| < 2^(R+2) and
//   STEP_SCALE < 2^(F+5)); clipping numerators -o, o - lim, lim - o, o are below 2^P in
//   magnitude (|o| <= 2^(P-1), lim < 2^PX <= 2^(P-2)), so lattice indices, quotients and
//   counts fit P bits (k_first < 2^P, k_last - k_first < 2^PX). Positions are computed modulo
//   2^PX: every issued position p satisfies 0 <= p < 2^PX, so the wrapped sum is exact.
// Structure: a set-up engine handles one ray at a time: direction and origin (incremental),
//   q = Σ d_i² (unsigned squares of |d_i|), dmvr_rsqrt, u = asr_rnd(d·y, k), step =
//   asr_rnd(u·STEP_SCALE, R) (sign and magnitude, so every multiplier is unsigned), the
//   clipping numerators, six P-cycle restoring dividers in parallel (ceil and floor for each
//   axis) and the bounds (the front end); then the back end forms p_first = o + k_first·step
//   by a P-cycle shift-and-add while the front end sets up the next ray, and pushes the ray
//   into a 2-entry FIFO. Throughput: one ray per 13 + 3·NEWTON_STEPS + P cycles of the front
//   end (51 by default, 38 in narrow; the back end needs P + 1), latency about twice that,
//   overlapped with the sampling of the rays ahead of it. The sampler takes rays from the FIFO
//   with no gap between rays and issues one beat per clock into its output register (the
//   unit's output flop).
`default_nettype none

module dmvr_ray_caster #(
  parameter  int unsigned RayBits   = 8,
  localparam int unsigned F         = dmvr_fixed_pkg::POS_FRAC,
  localparam int unsigned P         = dmvr_fixed_pkg::POS_INT + F,
  localparam int unsigned PX        = dmvr_fixed_pkg::DIM_BITS + F,
  localparam int unsigned NB        = dmvr_fixed_pkg::DIM_BITS + 1,
  localparam int unsigned DW        = dmvr_fixed_pkg::DIR_FRAC + 3,
  localparam int unsigned R         = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S         = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned SSW       = F + 5,
  localparam int unsigned SeedAddrBits = $clog2(3 << (S - 2)),
  localparam int unsigned CountBits = P,
  localparam int unsigned CtlWidth  = 3 + RayBits,
  localparam int unsigned SmpWidth  = 3 * PX + CtlWidth
) (
  input  logic                    clk_i,
  input  logic                    rst_i,

  input  logic [12:0]             width_i,
  input  logic [12:0]             height_i,
  input  logic [3*NB-1:0]         vol_dim_i,
  input  logic [3*P-1:0]          org_00_i,
  input  logic [3*P-1:0]          org_du_i,
  input  logic [3*P-1:0]          org_dv_i,
  input  logic [3*DW-1:0]         dir_00_i,
  input  logic [3*DW-1:0]         dir_du_i,
  input  logic [3*DW-1:0]         dir_dv_i,
  input  logic [3*SSW-1:0]        step_scale_i,

  input  logic                    seed_we_i,
  input  logic [SeedAddrBits-1:0] seed_addr_i,
  input  logic [R:0]              seed_data_i,

  input  logic                    start_i,
  output logic                    busy_o,

  output logic                    smp_valid_o,
  input  logic                    smp_ready_i,
  output logic [SmpWidth-1:0]     smp_data_o,

  input  logic                    stop_i,
  input  logic [RayBits-1:0]      stop_ray_i,
  input  logic                    skip_valid_i,
  input  logic [RayBits-1:0]      skip_ray_i,
  input  logic [CountBits-1:0]    skip_count_i,

  output logic [31:0]             rays_o
);

  if (RayBits < 1) begin : g_bad_ray_bits
    $error("dmvr_ray_caster: RayBits must be >= 1");
  end

  localparam int unsigned QB   = 2 * DW;      // q = d·d
  localparam int unsigned KB   = $clog2(QB);  // dmvr_rsqrt's k
  localparam int unsigned UM   = R + 2;       // |u|
  localparam int unsigned SM   = F + 7;       // |step|
  localparam int unsigned CntW = $clog2(P + 1);
  // FIFO entry: p_first, step (both modulo 2^PX), rem = k_last - k_first, ray, miss, frame end.
  localparam int unsigned EntW = 6 * PX + P + RayBits + 2;

  // ------------------------------------------------------------------------------------------
  // Set-up engine
  // ------------------------------------------------------------------------------------------
  typedef enum logic [3:0] {
    StIdle, StAbs, StSquare, StRsqrt, StRsqrtWait, StUMul, StURound, StSMul, StSRound, StNum,
    StDiv, StClip, StHand
  } setup_e;

  setup_e             st_q;
  logic [12:0]        px_q, py_q;
  logic [RayBits-1:0] ray_no_q;
  logic [3*DW-1:0]    dir_row_q, dir_q;
  logic [3*P-1:0]     org_row_q, org_q;
  logic               frame_last;
  assign frame_last = (px_q == width_i - 13'd1) && (py_q == height_i - 13'd1);

  // Per-axis set-up values.
  logic [3*DW-1:0]    dmag_q;
  logic [2:0]         dneg_q;
  logic [QB-1:0]      q_q;
  logic [R-1:0]       y_q;
  logic [KB-1:0]      k_q;
  logic               qzero_q;
  logic [3*(DW+R)-1:0] uprod_q;
  logic [3*UM-1:0]    umag_q;
  logic [3*(UM+SSW)-1:0] sprod_q;
  logic [3*SM-1:0]    smag_q;
  logic [2:0]         sneg_q;
  logic [3*P-1:0]     nlo_q, nhi_q;
  logic [2:0]         lo_pos_q, hi_neg_q, szero_q, inside_q;
  logic [CntW-1:0]    cnt_q;
  logic [3*P-1:0]     quo_lo_q, quo_hi_q;
  logic [3*SM-1:0]    rem_lo_q, rem_hi_q;
  logic [3*P-1:0]     num_lo_q, num_hi_q;   // numerators, shifted out MSB first
  logic [P-1:0]       kfirst_q, krem_q;
  logic               miss_q;
  logic [3*PX-1:0]    step2c_q;             // step modulo 2^PX
  // The back end: p_first = o + k_first·step by shift-and-add, then the push into the FIFO;
  // it works on one ray while the front end above sets up the next.
  logic               bk_valid_q, bk_push_q, bk_flast_q, bk_miss_q;
  logic [RayBits-1:0] bk_ray_q;
  logic [CntW-1:0]    bk_cnt_q;
  logic [P-1:0]       bk_kshift_q, bk_krem_q;
  logic [3*PX-1:0]    bk_org_q, bk_step_q, bk_acc_q;
  logic               hand;
  assign hand = (st_q == StHand) && !bk_valid_q;

  // The rsqrt: one q in flight, marked by side band bit 0.
  logic               rs_valid_o;
  logic [R-1:0]       rs_y;
  logic [KB-1:0]      rs_k;
  dmvr_rsqrt #(
    .QBits    (QB),
    .SideWidth(1)
  ) u_rsqrt (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .seed_we_i  (seed_we_i),
    .seed_addr_i(seed_addr_i),
    .seed_data_i(seed_data_i),
    .en_i       (1'b1),
    .q_i        (q_q),
    .side_i     (st_q == StRsqrt),
    .y_o        (rs_y),
    .k_o        (rs_k),
    .side_o     (rs_valid_o)
  );

  // Combinational helpers of the set-up stages.
  logic [QB-1:0]       q_d;
  logic [3*UM-1:0]     umag_d;
  logic [3*SM-1:0]     smag_d;
  logic [3*P-1:0]      nlo_d, nhi_d;
  logic [2:0]          lo_pos_d, hi_neg_d, inside_d;
  logic [P-1:0]        kfirst_d, klast_d;
  logic                miss_d;
  logic [3*PX-1:0]     step2c_d;

  // VOL_DIM registered (a frame register, constant during a frame and first used at StNum), so
  // that every operand of the clipping adders and compares below comes from a flop: fed from
  // the port, the verilated xc7 netlist settled `o_e <= lim_e` on a wrong value after
  // vol_dim_i changed, a frame's first ray then missed (docs/rtl.md, known defects).
  logic [3*NB-1:0] vol_dim_q;
  always_ff @(posedge clk_i) begin
    vol_dim_q <= vol_dim_i;
  end

  always_comb begin
    q_d = '0;
    for (int a = 0; a < 3; a++) begin
      q_d = q_d + QB'({{DW{1'b0}}, dmag_q[a*DW +: DW]} * {{DW{1'b0}}, dmag_q[a*DW +: DW]});
    end
  end

  for (genvar a = 0; a < 3; a++) begin : g_axis
    // u = asr_rnd(±|d|·y, k) in sign and magnitude: (|d|·y + 2^(k-1) - neg) >> k for k >= 1.
    logic [DW+R:0] uadd;
    logic [DW+R:0] ushift;
    assign uadd   = {1'b0, uprod_q[a*(DW+R) +: DW+R]} +
                    ((k_q == '0) ? '0 : (((DW+R+1)'(1) << (k_q - KB'(1))) - (DW+R+1)'(dneg_q[a])));
    assign ushift = uadd >> k_q;
    assign umag_d[a*UM +: UM] = qzero_q ? '0 : ushift[UM-1:0];
    logic unused_ushift;
    assign unused_ushift = ^ushift[DW+R:UM];

    // step = asr_rnd(±|u|·SS, R): (|u|·SS + 2^(R-1) - neg) >> R.
    logic [UM+SSW:0] sadd;
    assign sadd = {1'b0, sprod_q[a*(UM+SSW) +: UM+SSW]} + (UM+SSW+1)'(1 << (R - 1))
                  - (UM+SSW+1)'(dneg_q[a]);
    assign smag_d[a*SM +: SM] = sadd[R +: SM];
    logic unused_sadd;
    assign unused_sadd = ^{sadd[R-1:0], sadd[UM+SSW:R+SM]};

    // Clipping numerators (signed, P+1 bits): lo = s > 0 ? -o : o - lim, hi = lo + lim.
    logic signed [P:0] o_e, lim_e, lo_e, hi_e;
    assign o_e   = {org_q[a*P+P-1], org_q[a*P +: P]};
    assign lim_e = (P+1)'({vol_dim_q[a*NB +: NB] - NB'(1)}) <<< F;
    assign lo_e  = sneg_q[a] ? (o_e - lim_e) : -o_e;
    assign hi_e  = lo_e + lim_e;
    assign nlo_d[a*P +: P] = lo_e[P-1:0];
    assign nhi_d[a*P +: P] = hi_e[P-1:0];
    assign lo_pos_d[a] = !lo_e[P] && (lo_e != '0);
    assign hi_neg_d[a] = hi_e[P];
    assign inside_d[a] = !o_e[P] && (o_e <= lim_e);

    // step modulo 2^PX.
    logic [SM+PX:0] smag_e;
    assign smag_e = (SM+PX+1)'(smag_q[a*SM +: SM]);
    assign step2c_d[a*PX +: PX] = sneg_q[a] ? PX'(-smag_e) : PX'(smag_e);

    // Restoring dividers: floor(nlo / |s|) and floor(nhi / |s|), one quotient bit per cycle.
    logic [SM:0] rlo_sh, rhi_sh, rlo_sub, rhi_sub;
    logic [SM-1:0] div_s;
    assign div_s   = smag_q[a*SM +: SM];
    assign rlo_sh  = {rem_lo_q[a*SM +: SM], num_lo_q[a*P+P-1]};
    assign rhi_sh  = {rem_hi_q[a*SM +: SM], num_hi_q[a*P+P-1]};
    assign rlo_sub = rlo_sh - {1'b0, div_s};
    assign rhi_sub = rhi_sh - {1'b0, div_s};

    always_ff @(posedge clk_i) begin
      if (st_q == StNum) begin
        num_lo_q[a*P +: P] <= nlo_d[a*P +: P];
        num_hi_q[a*P +: P] <= nhi_d[a*P +: P];
        rem_lo_q[a*SM +: SM] <= '0;
        rem_hi_q[a*SM +: SM] <= '0;
        quo_lo_q[a*P +: P] <= '0;
        quo_hi_q[a*P +: P] <= '0;
      end else if (st_q == StDiv) begin
        num_lo_q[a*P +: P] <= num_lo_q[a*P +: P] << 1;
        num_hi_q[a*P +: P] <= num_hi_q[a*P +: P] << 1;
        // rlo_sh >= div_s when the subtraction does not borrow.
        rem_lo_q[a*SM +: SM] <= rlo_sub[SM] ? rlo_sh[SM-1:0] : rlo_sub[SM-1:0];
        rem_hi_q[a*SM +: SM] <= rhi_sub[SM] ? rhi_sh[SM-1:0] : rhi_sub[SM-1:0];
        quo_lo_q[a*P +: P] <= {quo_lo_q[a*P +: P-1], !rlo_sub[SM]};
        quo_hi_q[a*P +: P] <= {quo_hi_q[a*P +: P-1], !rhi_sub[SM]};
      end
    end
    logic unused_rsh;
    assign unused_rsh = rlo_sh[SM] ^ rhi_sh[SM];
  end

  // Bounds: lower_a = ceil(nlo/|s|) when nlo > 0 (else 0), upper_a = floor(nhi/|s|) (a miss
  // when nhi < 0); zero-step axes only test 0 <= o <= lim.
  logic [P-1:0] lo_a, hi_a;
  logic         bounded;
  always_comb begin
    kfirst_d = '0;
    klast_d  = '1;
    miss_d   = 1'b0;
    bounded  = 1'b0;
    for (int a = 0; a < 3; a++) begin
      lo_a = '0;
      if (lo_pos_q[a]) begin
        lo_a = quo_lo_q[a*P +: P] + P'(rem_lo_q[a*SM +: SM] != '0);
      end
      hi_a = quo_hi_q[a*P +: P];
      if (szero_q[a]) begin
        if (!inside_q[a]) miss_d = 1'b1;
      end else begin
        bounded = 1'b1;
        if (hi_neg_q[a]) miss_d = 1'b1;
        if (lo_a > kfirst_d) kfirst_d = lo_a;
        if (hi_a < klast_d) klast_d = hi_a;
      end
    end
    if (!bounded || klast_d < kfirst_d) miss_d = 1'b1;
  end

  // The FIFO towards the sampler.
  logic               fifo_in_ready, fifo_out_valid, fifo_out_ready;
  logic [EntW-1:0]    fifo_in, fifo_out;
  logic [1:0]         fifo_level;
  logic [3*PX-1:0]    pfirst;
  for (genvar a = 0; a < 3; a++) begin : g_pfirst
    assign pfirst[a*PX +: PX] = bk_org_q[a*PX +: PX] + bk_acc_q[a*PX +: PX];
  end
  assign fifo_in = {bk_flast_q, bk_miss_q, bk_ray_q, bk_krem_q, bk_step_q, pfirst};

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      bk_valid_q <= 1'b0;
      bk_push_q  <= 1'b0;
    end else if (hand) begin
      bk_valid_q <= 1'b1;
      bk_push_q  <= miss_q;
    end else if (bk_valid_q && bk_push_q) begin
      if (fifo_in_ready) begin
        bk_valid_q <= 1'b0;
        bk_push_q  <= 1'b0;
      end
    end else if (bk_valid_q && bk_cnt_q == CntW'(1)) begin
      bk_push_q <= 1'b1;
    end
  end

  always_ff @(posedge clk_i) begin
    if (hand) begin
      bk_flast_q  <= frame_last;
      bk_miss_q   <= miss_q;
      bk_ray_q    <= ray_no_q;
      bk_krem_q   <= krem_q;
      bk_kshift_q <= kfirst_q;
      bk_step_q   <= step2c_q;
      for (int a = 0; a < 3; a++) bk_org_q[a*PX +: PX] <= org_q[a*P +: PX];
      bk_acc_q    <= '0;
      bk_cnt_q    <= CntW'(P);
    end else if (bk_valid_q && !bk_push_q) begin
      // acc = acc·2 + (bit ? step : 0), over the bits of k_first, MSB first.
      for (int a = 0; a < 3; a++) begin
        bk_acc_q[a*PX +: PX] <= (bk_acc_q[a*PX +: PX] << 1) +
                                (bk_kshift_q[P-1] ? bk_step_q[a*PX +: PX] : '0);
      end
      bk_kshift_q <= bk_kshift_q << 1;
      bk_cnt_q    <= bk_cnt_q - CntW'(1);
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      st_q <= StIdle;
    end else begin
      unique case (st_q)
        StIdle:      if (start_i && !busy_q) st_q <= StAbs;
        StAbs:       st_q <= StSquare;
        StSquare:    st_q <= StRsqrt;
        StRsqrt:     st_q <= StRsqrtWait;
        StRsqrtWait: if (rs_valid_o) st_q <= StUMul;
        StUMul:      st_q <= StURound;
        StURound:    st_q <= StSMul;
        StSMul:      st_q <= StSRound;
        StSRound:    st_q <= StNum;
        StNum:       st_q <= StDiv;
        StDiv:       if (cnt_q == CntW'(1)) st_q <= StClip;
        StClip:      st_q <= StHand;
        StHand:      if (!bk_valid_q) st_q <= frame_last ? StIdle : StAbs;
        default:     st_q <= StIdle;
      endcase
    end
  end

  always_ff @(posedge clk_i) begin
    unique case (st_q)
      StIdle: begin
        px_q      <= '0;
        py_q      <= '0;
        ray_no_q  <= '0;
        dir_row_q <= dir_00_i;
        dir_q     <= dir_00_i;
        org_row_q <= org_00_i;
        org_q     <= org_00_i;
      end
      StAbs: begin
        for (int a = 0; a < 3; a++) begin
          dneg_q[a] <= dir_q[a*DW+DW-1];
          dmag_q[a*DW +: DW] <= dir_q[a*DW+DW-1] ? -dir_q[a*DW +: DW] : dir_q[a*DW +: DW];
        end
      end
      StSquare: q_q <= q_d;
      StRsqrtWait: begin
        y_q     <= rs_y;
        k_q     <= rs_k;
        qzero_q <= (q_q == '0);
      end
      StUMul: begin
        for (int a = 0; a < 3; a++) begin
          uprod_q[a*(DW+R) +: DW+R] <= (DW+R)'({{R{1'b0}}, dmag_q[a*DW +: DW]} *
                                               {{DW{1'b0}}, y_q});
        end
      end
      StURound: umag_q <= umag_d;
      StSMul: begin
        for (int a = 0; a < 3; a++) begin
          sprod_q[a*(UM+SSW) +: UM+SSW] <= (UM+SSW)'({{SSW{1'b0}}, umag_q[a*UM +: UM]} *
                                                     {{UM{1'b0}}, step_scale_i[a*SSW +: SSW]});
        end
      end
      StSRound: begin
        smag_q <= smag_d;
        for (int a = 0; a < 3; a++) begin
          sneg_q[a]  <= dneg_q[a] && (smag_d[a*SM +: SM] != '0);
          szero_q[a] <= (smag_d[a*SM +: SM] == '0);
        end
      end
      StNum: begin
        nlo_q    <= nlo_d;
        nhi_q    <= nhi_d;
        lo_pos_q <= lo_pos_d;
        hi_neg_q <= hi_neg_d;
        inside_q <= inside_d;
        step2c_q <= step2c_d;
        cnt_q    <= CntW'(P);
      end
      StDiv: cnt_q <= cnt_q - CntW'(1);
      StClip: begin
        kfirst_q <= kfirst_d;
        krem_q   <= klast_d - kfirst_d;
        miss_q   <= miss_d;
      end
      StHand: begin
        if (!bk_valid_q && !frame_last) begin
          ray_no_q <= ray_no_q + RayBits'(1);
          if (px_q == width_i - 13'd1) begin
            px_q <= '0;
            py_q <= py_q + 13'd1;
            for (int a = 0; a < 3; a++) begin
              dir_row_q[a*DW +: DW] <= dir_row_q[a*DW +: DW] + dir_dv_i[a*DW +: DW];
              dir_q[a*DW +: DW]     <= dir_row_q[a*DW +: DW] + dir_dv_i[a*DW +: DW];
              org_row_q[a*P +: P]   <= org_row_q[a*P +: P] + org_dv_i[a*P +: P];
              org_q[a*P +: P]       <= org_row_q[a*P +: P] + org_dv_i[a*P +: P];
            end
          end else begin
            px_q <= px_q + 13'd1;
            for (int a = 0; a < 3; a++) begin
              dir_q[a*DW +: DW] <= dir_q[a*DW +: DW] + dir_du_i[a*DW +: DW];
              org_q[a*P +: P]   <= org_q[a*P +: P] + org_du_i[a*P +: P];
            end
          end
        end
      end
      default: ;
    endcase
  end

  logic unused_setup;
  assign unused_setup = ^{nlo_q, nhi_q, org_q[P-1:PX], org_q[2*P-1:P+PX],
                          org_q[3*P-1:2*P+PX]};

  dmvr_fifo_sync #(
    .Width(EntW),
    .Depth(2)
  ) u_fifo (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (bk_valid_q && bk_push_q),
    .in_ready_o (fifo_in_ready),
    .in_data_i  (fifo_in),
    .out_valid_o(fifo_out_valid),
    .out_ready_i(fifo_out_ready),
    .out_data_o (fifo_out),
    .level_o    (fifo_level)
  );
  logic unused_level;
  assign unused_level = ^fifo_level;

  // ------------------------------------------------------------------------------------------
  // Sampler
  // ------------------------------------------------------------------------------------------
  logic               run_q, first_q, empty_q, flast_q, stop_pend_q, mul_q;
  logic [RayBits-1:0] ray_q;
  logic [3*PX-1:0]    p_q, step_q, macc_q;
  logic [P-1:0]       rem_q, mshift_q;
  logic [P:0]         skip_pend_q;
  logic [CntW-1:0]    mcnt_q;
  logic               ovalid_q, oflast_q;
  logic [SmpWidth-1:0] odata_q;
  logic [31:0]        rays_q;
  logic               busy_q;

  logic               slot, stop_hit, skip_hit, skip_start, pend_start, issue, issue_last;
  logic               load_ray;
  logic [P-1:0]       skip_m, pend_m;
  logic [P:0]         pend_sum;

  assign slot     = !ovalid_q || smp_ready_i;
  assign stop_hit = stop_i && run_q && (stop_ray_i == ray_q);
  assign skip_hit = skip_valid_i && run_q && !empty_q && !stop_pend_q && (skip_ray_i == ray_q);
  // A skip starts a shift-and-add when the sampler is free and the ray has samples left.
  assign skip_start = skip_hit && !mul_q && (skip_count_i != '0) && (rem_q != '0);
  assign skip_m     = (skip_count_i < rem_q) ? skip_count_i : rem_q;
  // Skips that arrived during a shift-and-add: one more for their sum, right after it (also
  // when a stop came after them: a skip taken before the stop still counts).
  assign pend_start = !mul_q && !skip_start && run_q && (skip_pend_q != '0) && (rem_q != '0);
  assign pend_m     = (skip_pend_q < (P+1)'(rem_q)) ? P'(skip_pend_q) : rem_q;
  assign issue      = run_q && !mul_q && !skip_start && !pend_start && slot;
  assign issue_last = issue && (empty_q || (rem_q == '0) || stop_hit || stop_pend_q);
  assign load_ray   = fifo_out_valid && (!run_q || issue_last);
  assign fifo_out_ready = load_ray;
  // Saturated at 2^P - 1 (>= every rem): the clamp to rem makes that exact.
  assign pend_sum   = ((skip_pend_q + (P+1)'(skip_count_i)) > (P+1)'({P{1'b1}})) ?
                      (P+1)'({P{1'b1}}) : skip_pend_q + (P+1)'(skip_count_i);

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      run_q    <= 1'b0;
      mul_q    <= 1'b0;
      ovalid_q <= 1'b0;
      busy_q   <= 1'b0;
      rays_q   <= '0;
    end else begin
      if (start_i && !busy_q) begin
        busy_q <= 1'b1;
        rays_q <= '0;
      end else if (ovalid_q && smp_ready_i && oflast_q) begin
        busy_q <= 1'b0;
      end
      if (slot) ovalid_q <= issue;
      if (issue && first_q) rays_q <= rays_q + 32'd1;
      if (load_ray) begin
        run_q <= 1'b1;
      end else if (issue_last) begin
        run_q <= 1'b0;
      end
      if (skip_start || pend_start) begin
        mul_q <= 1'b1;
      end else if (mul_q && mcnt_q == CntW'(1)) begin
        mul_q <= 1'b0;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (issue) begin
      odata_q  <= {ray_q, empty_q, issue_last, first_q, p_q};
      oflast_q <= issue_last && flast_q;
    end
    if (load_ray) begin
      {flast_q, empty_q, ray_q, rem_q, step_q, p_q} <= fifo_out;
      first_q     <= 1'b1;
      stop_pend_q <= 1'b0;
      skip_pend_q <= '0;
    end else begin
      if (stop_hit) stop_pend_q <= 1'b1;
      if (issue && !issue_last) begin
        first_q <= 1'b0;
        rem_q   <= rem_q - P'(1);
        for (int a = 0; a < 3; a++) p_q[a*PX +: PX] <= p_q[a*PX +: PX] + step_q[a*PX +: PX];
      end
      if (skip_start) begin
        rem_q    <= rem_q - skip_m;
        mshift_q <= skip_m;
        macc_q   <= '0;
        mcnt_q   <= CntW'(P);
      end else if (mul_q) begin
        if (skip_hit) skip_pend_q <= pend_sum;
        for (int a = 0; a < 3; a++) begin
          macc_q[a*PX +: PX] <= (macc_q[a*PX +: PX] << 1) +
                                (mshift_q[P-1] ? step_q[a*PX +: PX] : '0);
        end
        mshift_q <= mshift_q << 1;
        mcnt_q   <= mcnt_q - CntW'(1);
        if (mcnt_q == CntW'(1)) begin
          // The last product bit: p += m·step (the sum of this cycle's accumulator update).
          for (int a = 0; a < 3; a++) begin
            p_q[a*PX +: PX] <= p_q[a*PX +: PX] + (macc_q[a*PX +: PX] << 1) +
                               (mshift_q[P-1] ? step_q[a*PX +: PX] : '0);
          end
        end
      end else if (pend_start) begin
        rem_q       <= rem_q - pend_m;
        mshift_q    <= pend_m;
        macc_q      <= '0;
        mcnt_q      <= CntW'(P);
        skip_pend_q <= '0;
      end else begin
        skip_pend_q <= '0;
      end
    end
  end

  assign smp_valid_o = ovalid_q;
  assign smp_data_o  = odata_q;
  assign busy_o      = busy_q;
  assign rays_o      = rays_q;

`ifndef SYNTHESIS
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             smp_valid_o && !smp_ready_i |=> smp_valid_o && $stable(smp_data_o));
`endif

endmodule

`default_nettype wire
