// dmvr_composite: front-to-back compositing with early ray termination, and the MIP pixel.
//   Latency   : 3 cycles from a ray's ending sample in -> its pixel out; one sample per cycle
//   Interfaces: in_* shaded samples (valid/ready), pixel_* one pixel per ray (valid/ready),
//               stop_o/stop_ray_o ERT pulse (no ready), discarded_o, samples_o and
//               skipped_o counters, ert_i and mip_i frame registers
//   Model     : cpp_model/include/dmvr/fixed/composite.h  dmvr::composite(),
//               dmvr::composite_pixel(), dmvr::mip_pixel()  (bit-exact, used as
//               cpp_model/src/fixed/pipeline.cpp)
//   Test      : tests/unit/raycast/test_dmvr_composite.cpp
// Purpose: docs/interfaces.md §8.7 and the `shaded`, `pixel` and `stop` streams of §8.8.
//   in_data_i, LSB first: colour[3 x (C+1)] (r, g, b; each u(C+1).C <= 2^C), alpha[A+1]
//   (u(A+1).A <= 2^A), then ctl[3 + RayBits + LeapBits] (§8.8: first, last, empty, ray,
//   leaped: the ray's samples leaped before this one, docs/interfaces.md §11; an empty beat
//   is a whole ray without samples, its other fields are ignored). ert_i is ERT u(Q+1).Q and
//   mip_i the MIP mode, both held constant during a frame.
//   Ray slots (ray queueing, §8.10): rays may interleave beat by beat; a ray's slot is the low
//   log2(RaySlots) bits of its `ray` (RaySlots 1: one slot, rays back to back). Each slot keeps
//   its own Acc, Col and dropping state; a slot's beats come in ray order and its rays one
//   after another.
//   MIP (mip_i = 1): every beat is a whole ray (first = last = 1, the classified largest
//   density, dmvr_mip) or its empty beat; pixel channel asr_rnd(c_i * a * 255, C + A), black
//   for an empty ray, never terminated, no stop.
//   pixel_data_o, LSB first: rgb[3 x 8] (r, g, b: asr_rnd(Col_i * 255, Q)), terminated (ERT
//   stopped the ray before its last sample), ray [RayBits] (the ending beat's). One beat per
//   ray: after its last sample, its empty beat, or the sample that reached ERT.
//   Per sample: wgt = asr_rnd((2^Q - Acc) * a, A); Col_i = min(2^Q, Col_i + asr_rnd(wgt * c_i,
//   C)); Acc = min(2^Q, Acc + wgt). A sample with a != 0 whose Acc reaches ERT ends the ray
//   (a transparent sample changes nothing, so it cannot: pipeline.cpp does not composite it).
//   If that was not the ray's last sample (a terminated ray), stop_o is high for the one cycle
//   after it is taken (a pulse: the ray caster always takes it), and the ray's further samples
//   up to and including its `last` beat are taken and dropped; discarded_o counts them
//   (wrapping, reset to 0). A ray whose last sample reaches ERT ends normally, without stop.
//   stop_ray_o is the terminating sample's ray. samples_o counts the composited samples
//   (non-empty beats not dropped; in MIP mode 0: dmvr_mip counts there), skipped_o the samples
//   leaped before them (their `leaped`: a dropped beat's leaps came after its ray ended; added
//   a cycle after the beat is taken, so that the adder's operands come from flops), both
//   wrapping.
// Structure: stage 0 (at the input) closes the Acc recurrence in one cycle, a multiplier
// (Q+1) x (A+1) in the loop; stage 1 forms the colour terms wgt * c_i and accumulates Col; stage
// 2 scales the final Col to 8 bits into the output skid buffer. In MIP mode stage 1 forms
// c_i * a instead and stage 2 scales that. The pipeline advances whenever
// the skid buffer can take a beat, so in_ready_o is that buffer's registered ready.
`default_nettype none

module dmvr_composite #(
  parameter  int unsigned CountBits = 32,  // discarded_o, samples_o
  parameter  int unsigned RayBits   = 8,
  parameter  int unsigned RaySlots  = 1,   // rays interleaved: a power of 2, <= 2^RayBits
  parameter  int unsigned LeapBits  = 8,   // ctl's leaped count (dmvr_rpu_pkg::LEAP_BITS)
  localparam int unsigned C         = dmvr_fixed_pkg::COLOR_BITS,
  localparam int unsigned A         = dmvr_fixed_pkg::ALPHA_BITS,
  localparam int unsigned Q         = dmvr_fixed_pkg::ACCUM_BITS,
  localparam int unsigned CtlWidth  = 3 + RayBits + LeapBits,
  localparam int unsigned InWidth   = 3 * (C + 1) + (A + 1) + CtlWidth,
  localparam int unsigned PixWidth  = 3 * 8 + 1 + RayBits
) (
  input  logic                 clk_i,
  input  logic                 rst_i,

  input  logic [Q:0]           ert_i,
  input  logic                 mip_i,

  input  logic                 in_valid_i,
  output logic                 in_ready_o,
  input  logic [InWidth-1:0]   in_data_i,

  output logic                 pixel_valid_o,
  input  logic                 pixel_ready_i,
  output logic [PixWidth-1:0]  pixel_data_o,

  output logic                 stop_o,
  output logic [RayBits-1:0]   stop_ray_o,
  output logic [CountBits-1:0] discarded_o,
  output logic [CountBits-1:0] samples_o,
  output logic [CountBits-1:0] skipped_o
);

  if (CountBits < 1 || CountBits > 64) begin : g_bad_count_bits
    $error("dmvr_composite: CountBits must be 1..64");
  end
  if (RayBits < 1 || LeapBits < 1 || LeapBits > CountBits) begin : g_bad_ray_bits
    $error("dmvr_composite: RayBits must be at least 1, LeapBits 1..CountBits");
  end
  if (RaySlots < 1 || (RaySlots & (RaySlots - 1)) != 0 || $clog2(RaySlots) > RayBits)
  begin : g_bad_ray_slots
    $error("dmvr_composite: RaySlots must be a power of 2 and at most 2^RayBits");
  end
  if (Q < A || Q < C || A < 1 || C < 1) begin : g_bad_formats
    $error("dmvr_composite: needs 1 <= ALPHA_BITS, COLOR_BITS <= ACCUM_BITS");
  end

  // Field positions of in_data_i.
  localparam int unsigned AlphaLsb = 3 * (C + 1);
  localparam int unsigned CtlLsb   = AlphaLsb + A + 1;
  localparam int unsigned LastBit  = CtlLsb + 1;
  localparam int unsigned EmptyBit = CtlLsb + 2;
  localparam int unsigned RayLsb   = CtlLsb + 3;
  localparam int unsigned LeapLsb  = RayLsb + RayBits;
  // Products and their rounding constants (asr_rnd: add 2^(sh-1), shift right by sh).
  localparam int unsigned WgtProdW = (Q + 1) + (A + 1);  // (2^Q - Acc) * a
  localparam int unsigned ColProdW = (Q + 1) + (C + 1);  // wgt * c_i
  localparam int unsigned PixProdW = (Q + 1) + 8;        // Col_i * 255
  localparam int unsigned MipProdW = (C + 1) + (A + 1);  // c_i * a (MIP)
  localparam int unsigned MipPixW  = MipProdW + 8;       // c_i * a * 255
  localparam logic [WgtProdW-1:0] RndA = WgtProdW'(1) << (A - 1);
  localparam logic [ColProdW-1:0] RndC = ColProdW'(1) << (C - 1);
  localparam logic [PixProdW-1:0] RndQ = PixProdW'(1) << (Q - 1);
  localparam logic [MipPixW-1:0]  RndCA = MipPixW'(1) << (C + A - 1);
  localparam logic [Q:0]   One = (Q + 1)'(1) << Q;          // 1.0 in u(Q+1).Q
  localparam logic [Q+1:0] OneWide = (Q + 2)'(1) << Q;

  // A ray's state lives in its slot, the low SlotBits of its `ray` (one slot: bit 0, unused).
  localparam int unsigned SlotBits = RaySlots > 1 ? $clog2(RaySlots) : 1;

  // ---- stage 0: the Acc recurrence, termination, dropping ----
  logic [Q:0]     acc_q [RaySlots];         // opacity accumulator of each slot's ray
  logic [RaySlots-1:0] drop_q;              // the slot's ray terminated; drop up to its last
  logic [Q:0]     acc, acc_d;
  logic           drop, drop_d;
  logic [SlotBits-1:0] in_slot;
  logic [RayBits-1:0]  in_ray;
  logic           stop_q;
  logic [RayBits-1:0] stop_ray_q;
  logic [CountBits-1:0] discarded_q, samples_q, skipped_q;
  logic [LeapBits-1:0]  leaped_q;           // the last beat's count, for skipped_q
  logic           adv;                      // the pipeline moves at this edge
  logic           in_fire;
  logic [A:0]     in_alpha;
  logic           in_last, in_empty;
  logic [LeapBits-1:0] in_leaped;
  logic [Q:0]     trans;                    // 2^Q - Acc, the remaining transparency
  logic [Q:0]     wgt;
  logic [Q+1:0]   acc_sum;
  logic [Q:0]     acc_new;
  logic           reach;                    // this sample ends the ray by ERT
  logic           ends;                     // this beat ends the ray

  // Stage 1 registers: one composited sample on its way to the colour accumulators.
  logic           s1_valid_q, s1_valid_d;
  logic [Q:0]     s1_wgt_q;
  logic [3*(C+1)-1:0] s1_colour_q;
  logic           s1_end_q, s1_term_q;
  logic [RayBits-1:0] s1_ray_q;

  assign in_alpha = in_data_i[AlphaLsb +: A + 1];
  assign in_last  = in_data_i[LastBit];
  assign in_empty = in_data_i[EmptyBit];
  assign in_ray   = in_data_i[RayLsb +: RayBits];
  assign in_leaped = in_data_i[LeapLsb +: LeapBits];
  assign in_slot  = RaySlots > 1 ? in_ray[SlotBits-1:0] : '0;
  assign acc      = acc_q[in_slot];
  assign drop     = drop_q[in_slot];
  assign in_ready_o = adv;
  assign in_fire  = in_valid_i & in_ready_o;

  always_comb begin
    trans   = One - acc;
    wgt     = (Q + 1)'((WgtProdW'(trans) * WgtProdW'(in_alpha) + RndA) >> A);
    acc_sum = (Q + 2)'(acc) + (Q + 2)'(wgt);
    acc_new = (acc_sum > OneWide) ? One : acc_sum[Q:0];
    reach   = ~mip_i & ~in_empty & (in_alpha != '0) & (acc_new >= ert_i);
    ends    = in_empty | in_last | reach;
  end

  always_comb begin
    acc_d      = acc;
    drop_d     = drop;
    s1_valid_d = 1'b0;
    if (in_fire) begin
      if (drop) begin
        drop_d = ~in_last;
      end else begin
        s1_valid_d = 1'b1;
        acc_d      = ends ? '0 : acc_new;
        drop_d     = reach & ~in_last;
      end
    end
  end

  // Control state and the accumulators (a ray starts from Acc = 0) are reset.
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      for (int i = 0; i < RaySlots; i++) acc_q[i] <= '0;
    end else if (in_fire) begin
      acc_q[in_slot] <= acc_d;
    end
  end

  // A whole-vector update: Yosys 0.23's netlist lost variable-index bit writes here.
  logic [RaySlots-1:0] in_mask;
  assign in_mask = RaySlots'(1) << in_slot;
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      drop_q <= '0;
    end else if (in_fire) begin
      drop_q <= (drop_q & ~in_mask) | ({RaySlots{drop_d}} & in_mask);
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      stop_q      <= 1'b0;
      discarded_q <= '0;
      samples_q   <= '0;
      skipped_q   <= '0;
      leaped_q    <= '0;
      s1_valid_q  <= 1'b0;
    end else begin
      stop_q <= in_fire & ~drop & reach & ~in_last;
      if (in_fire && drop) begin
        discarded_q <= discarded_q + CountBits'(1);
      end
      if (in_fire && !drop && !in_empty && !mip_i) begin
        samples_q <= samples_q + CountBits'(1);
      end
      leaped_q  <= (in_fire && !drop && !in_empty && !mip_i) ? in_leaped : '0;
      skipped_q <= skipped_q + CountBits'(leaped_q);
      if (adv) begin
        s1_valid_q <= s1_valid_d;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (in_fire) begin
      stop_ray_q <= in_ray;
    end
  end

  always_ff @(posedge clk_i) begin
    if (adv && s1_valid_d) begin
      // MIP carries the alpha in s1_wgt_q (it is at most 2^A <= 2^Q).
      s1_wgt_q    <= in_empty ? '0 : (mip_i ? (Q + 1)'(in_alpha) : wgt);
      s1_colour_q <= in_data_i[0 +: 3 * (C + 1)];
      s1_end_q    <= ends;
      s1_term_q   <= reach & ~in_last;
      s1_ray_q    <= in_ray;
    end
  end

  // ---- stage 1: colour terms and the Col accumulators ----
  logic [3*(Q+1)-1:0] col_q [RaySlots];
  logic [3*(Q+1)-1:0] slot_col, col_new;  // slot_col: Col of the stage-1 beat's slot
  logic [SlotBits-1:0] s1_slot;
  logic               s2_valid_q, s2_valid_d;
  logic [3*(Q+1)-1:0] s2_col_q;
  logic [3*MipProdW-1:0] mip_prod, s2_mip_q;  // MIP: c_i * a
  logic               s2_term_q;
  logic [RayBits-1:0] s2_ray_q;

  assign s1_slot = RaySlots > 1 ? s1_ray_q[SlotBits-1:0] : '0;
  assign slot_col = col_q[s1_slot];
  for (genvar i = 0; i < 3; i++) begin : g_col
    logic [C:0]   c;
    logic [Q:0]   term;
    logic [Q+1:0] sum;
    assign c    = s1_colour_q[i * (C + 1) +: C + 1];
    assign term = (Q + 1)'((ColProdW'(s1_wgt_q) * ColProdW'(c) + RndC) >> C);
    assign sum  = (Q + 2)'(slot_col[i * (Q + 1) +: Q + 1]) + (Q + 2)'(term);
    assign col_new[i * (Q + 1) +: Q + 1] = (sum > OneWide) ? One : sum[Q:0];
    assign mip_prod[i * MipProdW +: MipProdW] = MipProdW'(c) * MipProdW'(s1_wgt_q[A:0]);
  end
  assign s2_valid_d = s1_valid_q & s1_end_q;

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      for (int i = 0; i < RaySlots; i++) col_q[i] <= '0;
    end else if (adv && s1_valid_q) begin
      col_q[s1_slot] <= s1_end_q ? '0 : col_new;
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s2_valid_q <= 1'b0;
    end else if (adv) begin
      s2_valid_q <= s2_valid_d;
    end
  end

  always_ff @(posedge clk_i) begin
    if (adv && s2_valid_d) begin
      s2_col_q  <= col_new;
      s2_mip_q  <= mip_prod;
      s2_term_q <= s1_term_q;
      s2_ray_q  <= s1_ray_q;
    end
  end

  // ---- stage 2: pixel channels asr_rnd(Col_i * 255, Q) into the output skid buffer ----
  logic [PixWidth-1:0] pix;

  for (genvar i = 0; i < 3; i++) begin : g_pix
    logic [PixProdW-1:0] col;
    logic [MipPixW-1:0]  prod;
    assign col  = PixProdW'(s2_col_q[i * (Q + 1) +: Q + 1]);
    assign prod = MipPixW'(s2_mip_q[i * MipProdW +: MipProdW]);
    // x * 255 as (x << 8) - x: no multiplier for the constant.
    assign pix[i * 8 +: 8] = mip_i ? 8'((((prod << 8) - prod) + RndCA) >> (C + A))
                                   : 8'((((col << 8) - col) + RndQ) >> Q);
  end
  assign pix[24]             = s2_term_q;
  assign pix[25 +: RayBits]  = s2_ray_q;

  dmvr_skid_buffer #(
    .Width(PixWidth)
  ) u_pixel (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (s2_valid_q),
    .in_ready_o (adv),
    .in_data_i  (pix),
    .out_valid_o(pixel_valid_o),
    .out_ready_i(pixel_ready_i),
    .out_data_o (pixel_data_o)
  );

  assign stop_o      = stop_q;
  assign stop_ray_o  = stop_ray_q;
  assign discarded_o = discarded_q;
  assign samples_o   = samples_q;
  assign skipped_o   = skipped_q;

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             pixel_valid_o && !pixel_ready_i |=> pixel_valid_o && $stable(pixel_data_o));
  // Unit values in range: colour <= 2^C, alpha <= 2^A (then Col <= Acc <= 2^Q, §8.7).
  InRange: assert property (@(posedge clk_i) disable iff (rst_i)
             in_valid_i && !in_data_i[EmptyBit] |->
             in_alpha <= (A + 1)'(1) << A &&
             in_data_i[0 * (C + 1) +: C + 1] <= (C + 1)'(1) << C &&
             in_data_i[1 * (C + 1) +: C + 1] <= (C + 1)'(1) << C &&
             in_data_i[2 * (C + 1) +: C + 1] <= (C + 1)'(1) << C);
  // The guards of §8.7 never engage on such input.
  AccGuard: assert property (@(posedge clk_i) disable iff (rst_i)
              in_fire && !drop && !in_empty |-> acc_sum <= OneWide);
  // In MIP mode every beat is a whole ray.
  MipWhole: assert property (@(posedge clk_i) disable iff (rst_i)
              in_valid_i && mip_i |-> in_data_i[CtlLsb] && in_data_i[LastBit]);
  // An empty beat is a whole ray: it never arrives inside one.
  logic [RaySlots-1:0] in_ray_q;  // the slot's ray has begun and not ended
  always_ff @(posedge clk_i) begin
    if (rst_i) in_ray_q <= '0;
    else if (in_fire) in_ray_q[in_slot] <= ~in_empty & ~in_last;
  end
  EmptyAlone: assert property (@(posedge clk_i) disable iff (rst_i)
                in_fire && in_empty |-> !in_ray_q[in_slot]);
`endif

endmodule

`default_nettype wire
