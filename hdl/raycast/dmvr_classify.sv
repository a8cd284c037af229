// dmvr_classify: post-classification of interpolated samples, by the TF table or by intervals.
//   Latency   : 3 cycles in -> out (table read | blend or interval compare | select + output
//               register), one sample per cycle
//   Interfaces: in_* density, gradient, ctl (valid/ready), out_* rgba, gradient, ctl
//               (valid/ready), tf_* host write port of the TF table, class_mode_i and
//               interval_* frame registers
//   Model     : cpp_model/include/dmvr/fixed/classify.h  dmvr::classify()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_classify.cpp
// Purpose: docs/interfaces.md §8.5 (not the gradient-magnitude modulation) with D =
//   DENSITY_BITS, W = WEIGHT_BITS, G = GRADIENT_BITS, C = COLOR_BITS, A = ALPHA_BITS, T =
//   TF_FRAC_BITS. An RGBA value is RgbaW = 3(C+1) + (A+1) bits, LSB first: r, g, b (u(C+1).C
//   each), a (u(A+1).A). The beat control field ctl [3 + RayBits], LSB first: first, last,
//   empty, ray; passed through unchanged with its beat.
//   in_data_i, LSB first: density [D+W] u(D+W).W, gradient [3 x (G+W)] (x, y, z; passed through
//   unchanged), ctl. On an empty beat the density is ignored.
//   out_data_o, LSB first: rgba [RgbaW], gradient [3 x (G+W)], ctl. rgba is 0 on an empty beat.
//   Frame registers (plain inputs, constant during a frame): class_mode_i (0 table, 1
//   intervals), interval_count_i (1..8), interval_lo_i and interval_hi_i [8 x (D+W+1)]
//   (u(D+W+1).W each, interval 0 at the LSB; registered inside, so a change applies to beats
//   taken from the next cycle on), interval_rgba_i [8 x RgbaW].
//   Table TF[2^D] x RgbaW, loaded by the host between frames: tf_we_i writes tf_data_i to
//   TF[tf_addr_i] at the clock edge (one entry per write; not while samples are in flight).
// Table mode, T = 0: TF[sat_u(asr_rnd(d, W), D)] (the nearest entry), from one RAM. T > 0:
//   j = d >> W, f = (d mod 2^W) >> (W - T), each field TF[j] + asr_rnd((TF[j+1] - TF[j]) f, T),
//   computed as (TF[j]·2^T + (TF[j+1] - TF[j])·f + 2^(T-1)) >> T in FB + T bits (FB the field's
//   width): the true value is a convex combination, so wrapping unsigned arithmetic in that
//   width is exact and no signed operand reaches the multiplier or its post-adder. f is forced
//   to 0 at j = 2^D - 1 (TF[j] alone). TF[j] and TF[j+1] have different parity, so the table is
//   two RAMs, even and odd entries, one synchronous read port each: j even reads E[j/2],
//   O[j/2]; j odd reads O[j>>1], E[(j>>1)+1].
// Interval mode: d_prev is the density of the previous beat taken of the same ray slot (rays
//   may interleave beat by beat, §8.10; a ray's slot is the low log2(RaySlots) bits of `ray`,
//   each slot a register written by its beats); a ray's first beat uses d_prev = d. Segment
//   [lo, hi] = [min, max](d_prev, d); hit_i = i < interval_count_i && lo <= HI_i && hi >= LO_i,
//   all eight in parallel; the first hit's INTERVAL_RGBA, else 0.
// Flow control: one global enable, as dmvr_interpolate: the stage registers (and the RAMs'
// read registers) advance whenever the output dmvr_skid_buffer can take a beat (its registered
// in_ready_o, which is also in_ready_o), so in_ready_o, out_valid_o and out_data_o come from
// flops and a stall freezes the pipeline without losing or duplicating a beat.
`default_nettype none

module dmvr_classify #(
  parameter int unsigned RayBits  = 8,
  parameter int unsigned RaySlots = 1,  // rays interleaved: a power of 2, <= 2^RayBits
  // Derived, do not override: the formats and stream widths.
  localparam int unsigned D = dmvr_fixed_pkg::DENSITY_BITS,
  localparam int unsigned W = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned G = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned C = dmvr_fixed_pkg::COLOR_BITS,
  localparam int unsigned A = dmvr_fixed_pkg::ALPHA_BITS,
  localparam int unsigned T = dmvr_fixed_pkg::TF_FRAC_BITS,
  localparam int unsigned RgbaW = 3 * (C + 1) + (A + 1),
  localparam int unsigned DensW = D + W,
  localparam int unsigned BoundW = D + W + 1,
  localparam int unsigned GradW = 3 * (G + W),
  localparam int unsigned CtlW = 3 + RayBits,
  localparam int unsigned InWidth = DensW + GradW + CtlW,
  localparam int unsigned OutWidth = RgbaW + GradW + CtlW
) (
  input  logic                  clk_i,
  input  logic                  rst_i,

  // Frame registers.
  input  logic                  class_mode_i,
  input  logic [3:0]            interval_count_i,
  input  logic [8*BoundW-1:0]   interval_lo_i,
  input  logic [8*BoundW-1:0]   interval_hi_i,
  input  logic [8*RgbaW-1:0]    interval_rgba_i,

  // Host write port of the TF table.
  input  logic                  tf_we_i,
  input  logic [D-1:0]          tf_addr_i,
  input  logic [RgbaW-1:0]      tf_data_i,

  input  logic                  in_valid_i,
  output logic                  in_ready_o,
  input  logic [InWidth-1:0]    in_data_i,

  output logic                  out_valid_o,
  input  logic                  out_ready_i,
  output logic [OutWidth-1:0]   out_data_o
);

  if (RayBits < 1) begin : g_bad_ray_bits
    $error("dmvr_classify: RayBits must be >= 1");
  end
  if (RaySlots < 1 || (RaySlots & (RaySlots - 1)) != 0 || $clog2(RaySlots) > RayBits)
  begin : g_bad_ray_slots
    $error("dmvr_classify: RaySlots must be a power of 2 and at most 2^RayBits");
  end
  if (T > W) begin : g_bad_tf_frac
    $error("dmvr_classify: TF_FRAC_BITS must be <= WEIGHT_BITS");
  end

  // Field positions.
  localparam int unsigned InGradOff = DensW;
  localparam int unsigned InCtlOff = DensW + GradW;
  localparam int unsigned FirstBit = InCtlOff + 0;
  localparam int unsigned RayLsb   = InCtlOff + 3;
  localparam int unsigned SlotBits = RaySlots > 1 ? $clog2(RaySlots) : 1;

  logic en;  // every stage register advances
  logic in_fire;
  logic skid_ready;

  assign en         = skid_ready;
  assign in_ready_o = en;
  assign in_fire    = in_valid_i & en;

  logic [DensW-1:0] in_dens;
  logic             in_first;
  assign in_dens  = in_data_i[0 +: DensW];
  assign in_first = in_data_i[FirstBit];

  // ---- Pass-through and control: valid flags reset, data not. ----
  logic             s1_valid_q, s2_valid_q;
  logic [GradW-1:0] s1_grad_q, s2_grad_q;
  logic [CtlW-1:0]  s1_ctl_q, s2_ctl_q;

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
      s1_grad_q <= in_data_i[InGradOff +: GradW];
      s1_ctl_q  <= in_data_i[InCtlOff +: CtlW];
      s2_grad_q <= s1_grad_q;
      s2_ctl_q  <= s1_ctl_q;
    end
  end

  logic s1_empty;
  assign s1_empty = s1_ctl_q[2];

  // ---- Table mode: stage 1 reads the RAM(s), stage 2 blends. ----
  logic [RgbaW-1:0] tf_d;  // stage 2's table result

  if (T == 0) begin : g_nearest
    // Nearest entry: sat_u(asr_rnd(d, W), D); the sum has one more bit than d.
    localparam logic [DensW:0] Half = (DensW + 1)'(1) << (W - 1);
    logic [DensW:0]   rnd;
    logic [D:0]       idx_wide;
    logic [D-1:0]     idx;
    logic [RgbaW-1:0] mem [2**D];
    logic [RgbaW-1:0] rd_q;
    logic             unused_rnd;

    assign rnd      = (DensW + 1)'(in_dens) + Half;
    assign idx_wide = rnd[W +: D + 1];
    assign idx      = idx_wide[D] ? '1 : idx_wide[D-1:0];
    assign unused_rnd = ^rnd[W-1:0];  // rounded away

    always_ff @(posedge clk_i) begin
      if (tf_we_i) begin
        mem[tf_addr_i] <= tf_data_i;
      end
    end
    always_ff @(posedge clk_i) begin
      if (en) begin
        rd_q <= mem[idx];
      end
    end
    assign tf_d = rd_q;
  end else begin : g_blend
    // Even and odd entries in two RAMs of 2^(D-1) (2 for D = 1: its entry 1 is never written
    // and only read where TF[j+1] is ignored).
    localparam int unsigned BankAW = (D > 1) ? D - 1 : 1;
    logic [D-1:0]      j;
    logic [T-1:0]      f, s1_f_q;
    logic              s1_odd_q;     // j odd: TF[j] is in the odd RAM
    logic [BankAW-1:0] even_addr, odd_addr, wr_addr;
    logic [RgbaW-1:0]  even_mem [2**BankAW];
    logic [RgbaW-1:0]  odd_mem [2**BankAW];
    logic [RgbaW-1:0]  even_q, odd_q, lo_e, hi_e;

    assign j         = in_dens[W +: D];
    // f = 0 at the last entry: TF[j] alone.
    assign f         = (j == '1) ? '0 : in_dens[W - T +: T];
    assign odd_addr  = BankAW'(j >> 1);
    assign even_addr = BankAW'(j >> 1) + BankAW'(j[0]);
    assign wr_addr   = BankAW'(tf_addr_i >> 1);

    always_ff @(posedge clk_i) begin
      if (tf_we_i && !tf_addr_i[0]) begin
        even_mem[wr_addr] <= tf_data_i;
      end
      if (tf_we_i && tf_addr_i[0]) begin
        odd_mem[wr_addr] <= tf_data_i;
      end
    end
    always_ff @(posedge clk_i) begin
      if (en) begin
        even_q   <= even_mem[even_addr];
        odd_q    <= odd_mem[odd_addr];
        s1_odd_q <= j[0];
        s1_f_q   <= f;
      end
    end

    // TF[j] and TF[j+1].
    assign lo_e = s1_odd_q ? odd_q : even_q;
    assign hi_e = s1_odd_q ? even_q : odd_q;

    // Per field k: 0..2 r, g, b (C+1 bits), 3 a (A+1 bits).
    for (genvar k = 0; k < 4; k++) begin : g_field
      localparam int unsigned FB = (k < 3) ? C + 1 : A + 1;
      localparam int unsigned Off = k * (C + 1);
      localparam int unsigned N = FB + T;
      localparam logic [N-1:0] Half = N'(1) << (T - 1);
      logic [N-1:0] a, b, diff, sum;
      logic         unused_sum;
      assign a    = N'(lo_e[Off +: FB]);
      assign b    = N'(hi_e[Off +: FB]);
      assign diff = b - a;  // modulo 2^N
      assign sum  = (a << T) + diff * N'(s1_f_q) + Half;
      assign tf_d[Off +: FB] = sum[T +: FB];
      assign unused_sum = ^sum[T-1:0];  // rounded away
    end
  end

  // ---- Interval mode: stage 1 forms the segment, stage 2 compares, stage 3 selects. ----
  logic [DensW-1:0] dprev_q [RaySlots];  // each slot's previous density
  logic [DensW-1:0] prev, seg_lo, seg_hi, s1_lo_q, s1_hi_q;
  logic [SlotBits-1:0] in_slot;

  assign in_slot = RaySlots > 1 ? in_data_i[RayLsb +: SlotBits] : '0;
  assign prev   = in_first ? in_dens : dprev_q[in_slot];
  assign seg_lo = (prev < in_dens) ? prev : in_dens;
  assign seg_hi = (prev < in_dens) ? in_dens : prev;

  always_ff @(posedge clk_i) begin
    if (in_fire) begin
      dprev_q[in_slot] <= in_dens;
    end
  end

  always_ff @(posedge clk_i) begin
    if (en) begin
      s1_lo_q <= seg_lo;
      s1_hi_q <= seg_hi;
    end
  end

  // The bounds are registered (a frame register's value applies from the next cycle): every
  // comparator operand comes from a flop. With the bounds straight from the ports, the xc7
  // netlist run gave wrong hits for some cycles after the bounds changed (carry chains fed by
  // top-level inputs), while the RTL was right; with registered bounds both agree.
  logic [8*BoundW-1:0] bound_lo_q, bound_hi_q;
  always_ff @(posedge clk_i) begin
    bound_lo_q <= interval_lo_i;
    bound_hi_q <= interval_hi_i;
  end

  logic [7:0] hit, first_hit;
  for (genvar i = 0; i < 8; i++) begin : g_interval
    assign hit[i] = (interval_count_i > 4'(i)) &&
                    ({1'b0, s1_lo_q} <= bound_hi_q[i*BoundW +: BoundW]) &&
                    ({1'b0, s1_hi_q} >= bound_lo_q[i*BoundW +: BoundW]);
  end
  // The first interval that overlaps: hit[i] and no lower hit. (Written as hit & (~hit + 1),
  // the lowest set bit, the Yosys 0.23 xc7 netlist mismatched the RTL: checked on 2 million
  // random vectors with cells_sim.v, wrong selections; the comparators alone matched.)
  assign first_hit[0] = hit[0];
  for (genvar i = 1; i < 8; i++) begin : g_first
    assign first_hit[i] = hit[i] & ~|hit[i-1:0];
  end

  // ---- Stage 2 registers; an empty beat leaves with rgba = 0. ----
  logic [RgbaW-1:0] s2_tf_q;
  logic [7:0]       s2_hit_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      s2_tf_q  <= s1_empty ? '0 : tf_d;
      s2_hit_q <= s1_empty ? '0 : first_hit;
    end
  end

  // ---- Stage 3: the mode's result (the first hit is one-hot) into the output skid buffer. ----
  logic [RgbaW-1:0]    rgba;
  logic [OutWidth-1:0] out_d;

  logic [8*RgbaW-1:0] iv_masked;
  logic [RgbaW-1:0]   iv;
  for (genvar i = 0; i < 8; i++) begin : g_select
    assign iv_masked[i*RgbaW +: RgbaW] =
        interval_rgba_i[i*RgbaW +: RgbaW] & {RgbaW{s2_hit_q[i]}};
  end
  always_comb begin
    iv = '0;
    for (int i = 0; i < 8; i++) begin
      iv = iv | iv_masked[i*RgbaW +: RgbaW];
    end
    rgba = class_mode_i ? iv : s2_tf_q;
  end

  assign out_d = {s2_ctl_q, s2_grad_q, rgba};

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
  // INTERVAL_COUNT is 1..8 (§8.1).
  CountRange: assert property (@(posedge clk_i) disable iff (rst_i)
                in_valid_i && class_mode_i |-> interval_count_i >= 4'd1 &&
                interval_count_i <= 4'd8);
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
