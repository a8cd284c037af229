// dmvr_ray_caster: walks a frame's pixels in raster order and issues each ray's lattice samples.
//   Latency   : start -> first beat about 2·P + 3·NEWTON_STEPS + 17 cycles (87 by default); then
//               one sample per clock while smp_ready_i is high and set-up keeps up (one ray
//               per 13 + 3·NEWTON_STEPS + P cycles, see Structure); up to RaySlots rays in
//               flight, their beats interleaved
//   Interfaces: frame registers (plain inputs, constant during a frame), seed_* host table
//               write (to dmvr_rsqrt), start_i/busy_o, smp_* sample stream (valid/ready),
//               stop_* pulses from compositing (no ready), map_* the occupancy map
//               (space leaping), rays_o
//   Model     : cpp_model/include/dmvr/fixed/ray_caster.h  dmvr::cast_ray(),
//               dmvr::sample_position()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_ray_caster.cpp
// Purpose: docs/interfaces.md §8.2 (F = POS_FRAC, U = DIR_FRAC, R = RSQRT_FRAC; P = POS_INT + F,
//   PX = DIM_BITS + F, DW = U + 3).
// Ports:
//   width_i, height_i [13]: 1..8191 pixels. vol_dim_i [3 × (DIM_BITS+1)]: n_x, n_y, n_z
//   (registered: a change applies from the next cycle).
//   org_00_i, org_du_i, org_dv_i [3 × P] s(P).F; dir_00_i, dir_du_i, dir_dv_i [3 × DW] s(DW).U;
//   step_scale_i [3 × (F+5)] u(F+5).F. Every vector LSB first (x, y, z). ray_slots_i
//   [log2(RaySlots + 1)]: the slots in use (RAY_SLOTS; 0 counts as 1, more than RaySlots as
//   RaySlots). ray_gang_i [log2(RaySlots + 1)]: rays per gang (RAY_GANG; 0, no gangs): ray n
//   of the frame (raster order) is in gang n / G, and only the oldest gang with a ray in a slot
//   issues, so the rays issuing entered together and sample near each other; later gangs' rays
//   wait in their slots. ray_burst_i [8]: beats a slot issues in a row while it can (RAY_BURST;
//   0 and 1, one). The host keeps every pixel's origin in s(P) and direction in s(DW) (they are
//   affine in px, py: the four corner pixels decide); the caster forms them by exact
//   incremental additions in those widths.
//   seed_we_i, seed_addr_i, seed_data_i: dmvr_rsqrt's SEED write port.
//   start_i: a one-cycle pulse starts a frame (ignored while busy_o). busy_o: high from the
//   start until the frame's last beat has left (smp_valid_o && smp_ready_i).
//   smp_data_o, LSB first: pos x, y, z [PX each, unsigned, 0 <= p_i <= (n_i - 1)·2^F], then
//   ctl [3 + RayBits + LeapBits]: first, last, empty, ray (§8.10: the ray's slot in the low
//   log2(RaySlots) bits, above them the pixel index py·width + px mod 2^(RayBits -
//   log2(RaySlots))), leaped (the ray's samples leaped since its previous beat). A ray's first
//   beat has first = 1 (in table mode it may follow leaped samples). A slot's beats come in
//   ray order and its rays in raster order; the slots' beats interleave.
//   A ray that misses the box is one beat with first = last = empty = 1 (pos don't care).
//   stop_i, stop_ray_i: if ray stop_ray_i is in a slot and its last beat has not
//   been issued (a beat in the output register counts as issued), its next issued beat (the
//   one after the beat presented now, if any) carries last = 1, at the next lattice position;
//   then the caster moves on. Otherwise ignored.
//   Space leaping (docs/interfaces.md §11): subcube_log2_i [LW] is L (0: no leaping; sub-cubes
//   of 2^L voxels, L <= DIM_BITS), intervals_i the classification mode (1: intervals), both
//   registered like vol_dim_i. map_addr_o [MapAddrBits], map_empty_i: the occupancy map's read
//   port, map_empty_i the bit (1 = empty) of the entry map_addr_o gave the cycle before
//   (dmvr_occupancy_map). A ray leaps over the samples of §11's rule, at most 2^LeapBits - 1
//   in a row, never its last; each beat carries the count of the ray's samples leaped since
//   its previous beat.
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
//   overlapped with the sampling of the rays ahead of it. The sampler holds RaySlots rays,
//   each slot with its position, count, leap state and leaped count. A ray from the FIFO goes
//   into the lowest free slot in use (a slot issuing its ray's last beat counts as free, so rays
//   follow each other without a gap); every clock the output register (the unit's output flop)
//   takes one beat from the first slot after the last one served that can issue (round robin),
//   or from the last one served again while its burst lasts. With leaping, a slot whose
//   position entered another sub-cube asks the map (the lowest such slot, one per cycle, three
//   cycles to the answer, issuing nothing meanwhile); a slot whose sample the rule leaps hands
//   it to the leaper (the lowest such slot, one leap per cycle), which moves it by the largest
//   power of two samples that stays in the sub-cube (a conservative count: landing inside,
//   it leaps on), so crossing a sub-cube takes about popcount(its samples) + 1 leaps.
`default_nettype none

module dmvr_ray_caster #(
  parameter  int unsigned RayBits   = 8,
  parameter  int unsigned RaySlots  = 1,   // rays in flight at most: a power of 2
  parameter  int unsigned LeapBits  = 8,   // a beat's leaped count (dmvr_rpu_pkg::LEAP_BITS)
  parameter  int unsigned MapAddrBits = 12,  // the occupancy map's entries (dmvr_skip_pkg)
  localparam int unsigned F         = dmvr_fixed_pkg::POS_FRAC,
  localparam int unsigned P         = dmvr_fixed_pkg::POS_INT + F,
  localparam int unsigned PX        = dmvr_fixed_pkg::DIM_BITS + F,
  localparam int unsigned NB        = dmvr_fixed_pkg::DIM_BITS + 1,
  localparam int unsigned DW        = dmvr_fixed_pkg::DIR_FRAC + 3,
  localparam int unsigned R         = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S         = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned SSW       = F + 5,
  localparam int unsigned SeedAddrBits = $clog2(3 << (S - 2)),
  localparam int unsigned LW        = dmvr_skip_pkg::LW,
  localparam int unsigned SNB       = dmvr_skip_pkg::NB,  // its functions' widths
  localparam int unsigned CtlWidth  = 3 + RayBits + LeapBits,
  localparam int unsigned SmpWidth  = 3 * PX + CtlWidth,
  localparam int unsigned SlotBits  = $clog2(RaySlots),  // the low bits of `ray`
  localparam int unsigned UseBits   = $clog2(RaySlots + 1)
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
  input  logic [UseBits-1:0]      ray_slots_i,
  input  logic [UseBits-1:0]      ray_gang_i,
  input  logic [7:0]              ray_burst_i,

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
  input  logic [LW-1:0]           subcube_log2_i,
  input  logic                    intervals_i,
  output logic [MapAddrBits-1:0]  map_addr_o,
  input  logic                    map_empty_i,

  output logic [31:0]             rays_o
);

  if (RaySlots < 1 || (RaySlots & (RaySlots - 1)) != 0 || RayBits <= SlotBits) begin
  : g_bad_ray_bits
    $error("dmvr_ray_caster: RaySlots must be a power of 2 and RayBits > log2(RaySlots)");
  end
  if (LeapBits < 1 || LeapBits > P || MapAddrBits < 1 || MapAddrBits > 3 * SNB) begin
  : g_bad_leap_bits
    $error("dmvr_ray_caster: needs 1 <= LeapBits <= P and 1 <= MapAddrBits <= 3·NB");
  end

  localparam int unsigned QB   = 2 * DW;      // q = d·d
  localparam int unsigned KB   = $clog2(QB);  // dmvr_rsqrt's k
  localparam int unsigned UM   = R + 2;       // |u|
  localparam int unsigned SM   = F + 7;       // |step|
  localparam int unsigned CntW = $clog2(P + 1);
  localparam int unsigned PixBits = RayBits - SlotBits;  // of the pixel index, in `ray`
  // FIFO entry: p_first, step (both modulo 2^PX), rem = k_last - k_first, pixel, miss, frame end.
  localparam int unsigned EntW = 6 * PX + P + PixBits + 2;

  // ------------------------------------------------------------------------------------------
  // Set-up engine
  // ------------------------------------------------------------------------------------------
  typedef enum logic [3:0] {
    StIdle, StAbs, StSquare, StRsqrt, StRsqrtWait, StUMul, StURound, StSMul, StSRound, StNum,
    StDiv, StClip, StHand
  } setup_e;

  setup_e             st_q;
  logic [12:0]        px_q, py_q;
  logic [PixBits-1:0] ray_no_q;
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
  logic [PixBits-1:0] bk_ray_q;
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
          ray_no_q <= ray_no_q + PixBits'(1);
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
  // Sampler: RaySlots ray slots sharing one stepping datapath, one map check and one leaper
  // ------------------------------------------------------------------------------------------
  localparam int unsigned SlotW = RaySlots > 1 ? SlotBits : 1;
  // The longest run of leaped samples (a replication: Yosys 0.23 made a parameter's '1 one bit).
  localparam logic [LeapBits-1:0] LeapMax = {LeapBits{1'b1}};
  localparam int unsigned ShW = $clog2(PX + (1 << LW));   // F + L

  // Per slot: the ray in it (registers written only through the shared datapaths below).
  logic [RaySlots-1:0] run_q, first_q, empty_q, stop_pend_q;
  logic [PixBits-1:0] pix_q [RaySlots];
  logic [3*PX-1:0]    p_q [RaySlots];
  logic [3*PX-1:0]    step_q [RaySlots];
  logic [P-1:0]       rem_q [RaySlots];
  // Space leaping, per slot: the map bit of p's sub-cube is known (known_q) and says empty
  // (void_q), a check of it is in flight (chk_q), p entered its sub-cube from another one or is
  // the ray's first position (entered_q), and the samples leaped since the last beat issued.
  logic [RaySlots-1:0] known_q, void_q, chk_q, entered_q;
  logic [LeapBits-1:0] leaped_q [RaySlots];

  logic               ovalid_q, flast_loaded_q;
  logic [SmpWidth-1:0] odata_q;
  logic [31:0]        rays_q;
  logic               busy_q;
  logic               out_free, load_ray, any_grant, any_free, issue, issue_last;
  logic [SlotW-1:0]   rr_q, grant_idx, load_idx;
  logic [RaySlots-1:0] can_issue, usable, free, in_gang, holds, wants_check, wants_leap;

  // Gangs: each slot's ray's gang modulo 2·RaySlots (more than the gangs that can be in slots
  // at once), the gang issuing, and the gang loading with its rays loaded so far.
  localparam int unsigned GangW = SlotBits + 1;
  logic [GangW-1:0]   gang_q [RaySlots];
  logic [GangW-1:0]   issue_gang_q, load_gang_q;
  logic [UseBits-1:0] load_count_q;
  logic               gang_loaded, gang_done;
  // Bursts: the beats slot rr_q has issued in a row (saturated).
  logic [7:0]         turn_q;
  logic               stay;

  // The frame's sub-cube grid (registered, like VOL_DIM): leaping on, the position bits that
  // name a sub-cube (p and p' lie in different ones iff (p ^ p') & hi_mask_q != 0 on an axis),
  // the shift to a sub-cube coordinate and the entry's field widths (dmvr_skip_pkg).
  logic               leap_on_q, intervals_q;
  logic [PX-1:0]      hi_mask_q;
  logic [ShW-1:0]     cshift_q;
  logic [LW-1:0]      bx_q, by_q;
  always_ff @(posedge clk_i) begin
    leap_on_q   <= subcube_log2_i != '0;
    intervals_q <= intervals_i;
    cshift_q    <= ShW'(F) + ShW'(subcube_log2_i);
    hi_mask_q   <= {PX{1'b1}} << (ShW'(F) + ShW'(subcube_log2_i));
    bx_q        <= dmvr_skip_pkg::field_bits((SNB + 1)'(vol_dim_i[0 +: NB]), subcube_log2_i);
    by_q        <= dmvr_skip_pkg::field_bits((SNB + 1)'(vol_dim_i[NB +: NB]), subcube_log2_i);
  end
  // Whether two positions lie in different sub-cubes.
  function automatic logic crosses(input logic [3*PX-1:0] a, input logic [3*PX-1:0] b,
                                   input logic [PX-1:0] mask);
    crosses = 1'b0;
    for (int x = 0; x < 3; x++) begin
      if (((a[x*PX +: PX] ^ b[x*PX +: PX]) & mask) != '0) crosses = 1'b1;
    end
  endfunction

  assign out_free = !ovalid_q || smp_ready_i;

  // A stop names its slot in the low bits of its ray; it hits if that slot's ray has the rest.
  logic [SlotW-1:0] stop_slot;
  logic             stop_hit;
  assign stop_slot = RaySlots > 1 ? stop_ray_i[SlotW-1:0] : '0;
  assign stop_hit  = stop_i && run_q[stop_slot] &&
                     pix_q[stop_slot] == stop_ray_i[RayBits-1 -: PixBits];

  for (genvar s = 0; s < RaySlots; s++) begin : g_slot
    // A slot with samples left to decide on (not its last, no stop pending) holds its beat
    // until its sub-cube's map bit is known, and leaps instead while the rule of
    // docs/interfaces.md §11 leaps its sample: the sub-cube is empty and, in interval mode,
    // the sample neither the ray's first nor the one entering the sub-cube.
    assign holds[s]       = leap_on_q && run_q[s] && !empty_q[s] && !stop_pend_q[s] &&
                            rem_q[s] != '0;
    assign wants_check[s] = holds[s] && !known_q[s] && !chk_q[s];
    assign wants_leap[s]  = holds[s] && known_q[s] && void_q[s] && leaped_q[s] != LeapMax &&
                            !(intervals_q && (first_q[s] || entered_q[s]));
    assign in_gang[s]    = gang_q[s] == issue_gang_q;
    // (A check in flight holds the slot even after a stop: its answer belongs to this ray.)
    assign can_issue[s]  = run_q[s] && !chk_q[s] &&
                           !(holds[s] && (!known_q[s] || wants_leap[s])) &&
                           (ray_gang_i == '0 || in_gang[s]);
    // Slots at or above RAY_SLOTS stay empty (slot 0 is always used).
    assign usable[s] = (s == 0) || (UseBits'(s) < ray_slots_i);
    assign free[s]   = usable[s] && (!run_q[s] || (issue_last && grant_idx == SlotW'(s)));
  end

  // Round robin: the slot last granted while its burst lasts, else the first slot after it that
  // can issue; rays from the FIFO go into the lowest free slot (one ending its ray now counts
  // as free); the map check and the leaper each take the lowest slot that wants them.
  logic [SlotW-1:0] chk_idx, leap_idx;
  logic             any_check, any_leap;
  assign stay = ray_burst_i > 8'd1 && turn_q < ray_burst_i && can_issue[rr_q];
  if (RaySlots == 1) begin : g_one_slot
    assign grant_idx = '0;
    assign any_grant = can_issue[0];
    assign load_idx  = '0;
    assign any_free  = free[0];
    assign chk_idx   = '0;
    assign any_check = wants_check[0];
    assign leap_idx  = '0;
    assign any_leap  = wants_leap[0];
    logic unused_one_slot;
    assign unused_one_slot = ^{rr_q, stay};
  end else begin : g_slots
    always_comb begin
      grant_idx = rr_q;
      any_grant = 1'b0;
      for (int i = RaySlots; i >= 1; i--) begin  // the last match, the nearest after rr_q, wins
        if (can_issue[SlotW'(rr_q + SlotW'(i))]) begin
          grant_idx = SlotW'(rr_q + SlotW'(i));
          any_grant = 1'b1;
        end
      end
      if (stay) grant_idx = rr_q;
    end
    always_comb begin
      load_idx  = '0;
      any_free  = 1'b0;
      chk_idx   = '0;
      any_check = 1'b0;
      leap_idx  = '0;
      any_leap  = 1'b0;
      for (int i = RaySlots - 1; i >= 0; i--) begin
        if (free[i]) begin
          load_idx = SlotW'(i);
          any_free = 1'b1;
        end
        if (wants_check[i]) begin
          chk_idx   = SlotW'(i);
          any_check = 1'b1;
        end
        if (wants_leap[i]) begin
          leap_idx = SlotW'(i);
          any_leap = 1'b1;
        end
      end
    end
  end
  assign issue          = any_grant && out_free;
  assign issue_last     = issue && (empty_q[grant_idx] || rem_q[grant_idx] == '0 ||
                                    stop_pend_q[grant_idx] ||
                                    (stop_hit && stop_slot == grant_idx));
  assign load_ray       = fifo_out_valid && any_free;
  assign fifo_out_ready = load_ray;

  // The granted slot's next position and count.
  logic [3*PX-1:0] stepped;
  logic [P-1:0]    counted;
  for (genvar a = 0; a < 3; a++) begin : g_step
    assign stepped[a*PX +: PX] = p_q[grant_idx][a*PX +: PX] + step_q[grant_idx][a*PX +: PX];
  end
  assign counted = rem_q[grant_idx] - P'(1);

  // The map check, in three cycles: the entry of the slot's sub-cube into map_addr_o, the map's
  // registered read, then the bit into the slot. The slot's position stays put meanwhile (it
  // neither issues nor leaps while its bit is unknown).
  logic             chk1_q, chk2_q;
  logic [SlotW-1:0] chk1_slot_q, chk2_slot_q;
  logic [MapAddrBits-1:0] map_addr_q;
  logic [3*SNB-1:0] chk_entry;
  logic [3*PX-1:0]  chk_shifted;
  for (genvar a = 0; a < 3; a++) begin : g_chk
    assign chk_shifted[a*PX +: PX] = p_q[chk_idx][a*PX +: PX] >> cshift_q;
  end
  assign chk_entry = dmvr_skip_pkg::entry(SNB'(chk_shifted[0 +: PX]),
                                          SNB'(chk_shifted[PX +: PX]),
                                          SNB'(chk_shifted[2*PX +: PX]), bx_q, by_q);
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      chk1_q <= 1'b0;
      chk2_q <= 1'b0;
    end else begin
      chk1_q <= any_check;
      chk2_q <= chk1_q;
    end
  end
  always_ff @(posedge clk_i) begin
    chk1_slot_q <= chk_idx;
    chk2_slot_q <= chk1_slot_q;
    map_addr_q  <= MapAddrBits'(chk_entry);
  end
  assign map_addr_o = map_addr_q;
  logic unused_chk;
  assign unused_chk = ^{chk_entry, chk_shifted};  // the bits above the map's and coordinates'

  // The leaper: the leaping slot moves by m = 2^j samples, j the largest with m <= rem, m <=
  // LeapMax - leaped and p + m·step in p's sub-cube (so are the m samples leaped, the sub-cube
  // being convex); j = 0 always qualifies (sample k itself lies in it). m <= rem keeps every
  // landing inside the volume, so the sums modulo 2^PX are exact. A landing in the sub-cube is
  // leaped on from; one past it needs the next sub-cube's bit.
  logic [3*PX-1:0] lp, lstep, landing;
  logic [3*PX-1:0] lands [LeapBits];
  logic [LeapBits-1:0] lok;
  logic [LeapBits-1:0] lm;
  logic            lcross;
  assign lp    = p_q[leap_idx];
  assign lstep = step_q[leap_idx];
  for (genvar j = 0; j < LeapBits; j++) begin : g_land
    for (genvar a = 0; a < 3; a++) begin : g_axis
      assign lands[j][a*PX +: PX] = lp[a*PX +: PX] + (lstep[a*PX +: PX] << j);
    end
    assign lok[j] = (P+1)'(1) << j <= (P+1)'(rem_q[leap_idx]) &&
                    (LeapBits+1)'(1) << j <= (LeapBits+1)'(LeapMax - leaped_q[leap_idx]) &&
                    (j == 0 || !crosses(lands[j], lp, hi_mask_q));
  end
  always_comb begin
    landing = lands[0];
    lm      = LeapBits'(1);
    for (int j = 1; j < LeapBits; j++) begin
      if (lok[j]) begin
        landing = lands[j];
        lm      = LeapBits'(1) << j;
      end
    end
  end
  assign lcross = crosses(landing, lp, hi_mask_q);

  // The slots' registers: a slot takes the FIFO's ray when loaded, the stepped position when
  // granted, the landing when leaping, the map bit when its check returns, and the stops for its
  // ray. (No two of the loaded, granted, leaping and checked slots are the same, but a slot
  // ending its ray now may be loaded: the load comes last.) The one-bit flags are whole vectors
  // under one-hot masks: Yosys 0.23's netlists lost variable-index bit writes.
  logic [RaySlots-1:0] ended, advanced, loaded, stopped, leapt, checked, asked, moved, crossed;
  logic                step_cross;
  assign step_cross = crosses(stepped, p_q[grant_idx], hi_mask_q);
  assign ended    = {RaySlots{issue_last}} & (RaySlots'(1) << grant_idx);
  assign advanced = {RaySlots{issue && !issue_last}} & (RaySlots'(1) << grant_idx);
  assign leapt    = {RaySlots{any_leap}} & (RaySlots'(1) << leap_idx);
  assign loaded   = {RaySlots{load_ray}} & (RaySlots'(1) << load_idx);
  assign stopped  = {RaySlots{stop_hit}} & (RaySlots'(1) << stop_slot);
  assign asked    = {RaySlots{any_check}} & (RaySlots'(1) << chk_idx);
  assign checked  = {RaySlots{chk2_q}} & (RaySlots'(1) << chk2_slot_q);
  // Moved to the next sample or leaped, and whether that left the sub-cube.
  assign moved    = advanced | leapt;
  assign crossed  = (advanced & {RaySlots{step_cross}}) | (leapt & {RaySlots{lcross}});
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      run_q <= '0;
      chk_q <= '0;
    end else begin
      run_q <= (run_q & ~ended) | loaded;
      chk_q <= (chk_q & ~checked) | asked;
    end
  end

  always_ff @(posedge clk_i) begin
    first_q     <= (first_q & ~advanced) | loaded;
    stop_pend_q <= (stop_pend_q | stopped) & ~loaded;
    empty_q     <= (empty_q & ~loaded) | ({RaySlots{fifo_out[EntW-2]}} & loaded);
    // Without leaping every bit counts as known (and occupied).
    known_q     <= (((known_q & ~crossed) | checked) & ~loaded) |
                   ({RaySlots{!leap_on_q}} & loaded);
    void_q      <= (void_q & ~checked & ~loaded) | ({RaySlots{map_empty_i}} & checked);
    entered_q   <= (entered_q & ~moved) | crossed | loaded;
  end

  always_ff @(posedge clk_i) begin
    if (issue && !issue_last) begin
      rem_q[grant_idx] <= counted;
      p_q[grant_idx]   <= stepped;
    end
    if (issue) leaped_q[grant_idx] <= '0;  // carried by the beat
    if (any_leap) begin
      rem_q[leap_idx]    <= rem_q[leap_idx] - P'(lm);
      p_q[leap_idx]      <= landing;
      leaped_q[leap_idx] <= leaped_q[leap_idx] + lm;
    end
    if (load_ray) begin
      {pix_q[load_idx], rem_q[load_idx], step_q[load_idx], p_q[load_idx]} <= fifo_out[EntW-3:0];
      gang_q[load_idx]   <= load_gang_q;
      leaped_q[load_idx] <= '0;
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      ovalid_q       <= 1'b0;
      busy_q         <= 1'b0;
      rays_q         <= '0;
      rr_q           <= '0;
      turn_q         <= '0;
      flast_loaded_q <= 1'b0;
      issue_gang_q   <= '0;
      load_gang_q    <= '0;
      load_count_q   <= '0;
    end else begin
      // The frame ends when its last ray has been loaded, every slot is done and the output
      // register's beat is taken.
      if (start_i && !busy_q) begin
        busy_q         <= 1'b1;
        rays_q         <= '0;
        flast_loaded_q <= 1'b0;
        turn_q         <= '0;
        issue_gang_q   <= '0;
        load_gang_q    <= '0;
        load_count_q   <= '0;
      end else begin
        if (ovalid_q && smp_ready_i && flast_loaded_q && run_q == '0) busy_q <= 1'b0;
        if (load_ray && fifo_out[EntW-1]) flast_loaded_q <= 1'b1;
        if (load_ray) begin
          load_count_q <= gang_loaded ? '0 : load_count_q + UseBits'(1);
          if (gang_loaded) load_gang_q <= load_gang_q + GangW'(1);
        end
        if (gang_done) issue_gang_q <= issue_gang_q + GangW'(1);
      end
      if (out_free) ovalid_q <= any_grant;
      if (issue && first_q[grant_idx]) rays_q <= rays_q + 32'd1;
      if (issue) begin
        rr_q   <= grant_idx;
        turn_q <= grant_idx != rr_q ? 8'd1 : turn_q + {7'd0, turn_q != 8'hff};
      end
    end
  end

  // The ray loaded now is its gang's last; the issuing gang is done when none of its rays is
  // in a slot and all of them have been loaded (the loading gang is a later one).
  assign gang_loaded = load_count_q + UseBits'(1) == ray_gang_i;
  assign gang_done   = ray_gang_i != '0 && (run_q & in_gang) == '0 && load_gang_q != issue_gang_q;

  always_ff @(posedge clk_i) begin
    if (issue) begin
      odata_q <= {leaped_q[grant_idx],
                  RayBits'({pix_q[grant_idx], SlotW'(grant_idx)} >> (SlotW - SlotBits)),
                  empty_q[grant_idx], issue_last, first_q[grant_idx], p_q[grant_idx]};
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
