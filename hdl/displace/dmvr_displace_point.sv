// dmvr_displace_point: the scan displacement unit's point datapath: a point interpolated between
// two samples at an exact parameter, its texture coordinates divided, its four texels fetched and
// filtered, and the point displaced.
//   Latency   : SCREEN_BITS + UNIT_BITS + 3 cycles in -> texture request (56), one cycle
//               texture response -> out; one point per cycle; SCREEN_BITS + 1 cycles in ->
//               tagged_* (27; with perspective and a wrapping map 55, beside the request)
//   Interfaces: in_* point jobs (valid/ready), tex_req_* / tex_rsp_* the texture port (in order,
//               any latency, valid/ready), out_* points (valid/ready), frame registers
//   Model     : cpp_model/include/dmvr/fixed/scan_point.h  dmvr::fixed_scan_sample(),
//               dmvr::fixed_displace_sample()   (bit-exact)
//   Test      : tests/unit/displace/test_dmvr_displace_point.cpp
// Purpose: docs/interfaces.md §12.5 and §12.6, with SB = SCREEN_BITS, ON = 2·SB + 1,
//   S = SAMPLE_BITS (a dmvr_displace_pkg::displace_sample_t), M = MAP_SIDE_BITS.
//   in_data_i, LSB first: t_num[SB], t_den[SB] (unsigned), x[SB], y[SB] (signed),
//   offset_num[ON] (signed), offset_den[SB], offset_on_y, vertex, first, a[S], b[S],
//   tag[TagBits]. A job's context is its samples a and b (b unwrapped towards a); they are read
//   on a `first` job and hold for the jobs after it up to the next `first`.
//   Preconditions (the edge walker's and span interpolator's jobs meet them): 0 <= t_num <=
//   t_den, t_den > 0, offset_den > 0; the offset and x or y plus it fit in SB bits; |u| and
//   |u·q| (and v) below 5.5 units; q > 0.
//   tex_req_data_o, LSB first: i0, i1 (u taps), j0, j1 (v taps), M bits each: the texels
//   (i0, j0), (i1, j0), (i0, j1), (i1, j1), which tex_rsp_data_i returns in that order, 16 bits
//   each, one response per request, in request order.
//   out_data_o, LSB first: the sample[S] (u and v those the sampler used), the displaced point
//   H = (x, y, z, w) [4 x HOMOG_BITS], tag[TagBits].
//   tagged_*: a pulse with the sample of a job whose tag is not 0, long before its point:
//   sample[S], tag[TagBits]. It comes as the job leaves the interpolation, with u = u·q and
//   v = v·q (right in screen interpolation); with perspective_i and wrap_u_i (u is needed to
//   unwrap) as it leaves the division, with u and v divided.
//   Frame registers (constant while jobs are in flight): perspective_i (u = (u·q)/q, else u·q
//   is u), wrap_u_i, map_width_i and map_height_i (1..2^M).
// Structure: the front (dividers for t and for the offset, the interpolation, dividers for u and
//   v, the taps) moves on one enable, en, which drops only while the taps' register cannot push
//   its request; a context FIFO holds each context from its first job's entry until that job is
//   interpolated, and a register holds it for the jobs after it. The request goes to tex_req_*
//   through a FIFO and the rest of the point waits in a pending FIFO of the same depth, which
//   bounds the requests outstanding; a response and its pending point are filtered and
//   displaced into the output skid buffer.
`default_nettype none

module dmvr_displace_point #(
  parameter  int unsigned TagBits   = 8,
  parameter  int unsigned CtxDepth  = 32,  // contexts in flight; 32 keeps one-job contexts at rate
  parameter  int unsigned PendDepth = 8,   // texture requests outstanding
  // Derived, do not override: the stream widths.
  localparam int unsigned SB        = dmvr_displace_pkg::SCREEN_BITS,
  localparam int unsigned S         = dmvr_displace_pkg::SAMPLE_BITS,
  localparam int unsigned M         = dmvr_displace_pkg::MAP_SIDE_BITS,
  localparam int unsigned HB        = dmvr_displace_pkg::HOMOG_BITS,
  localparam int unsigned XB        = dmvr_displace_pkg::TEXEL_BITS,
  localparam int unsigned ON        = 2 * SB + 1,
  localparam int unsigned JobBits   = 5 * SB + ON + 3,
  localparam int unsigned InWidth   = JobBits + 2 * S + TagBits,
  localparam int unsigned OutWidth  = S + 4 * HB + TagBits
) (
  input  logic                clk_i,
  input  logic                rst_i,

  input  logic                perspective_i,
  input  logic                wrap_u_i,
  input  logic [M:0]          map_width_i,
  input  logic [M:0]          map_height_i,

  input  logic                in_valid_i,
  output logic                in_ready_o,
  input  logic [InWidth-1:0]  in_data_i,

  output logic                tex_req_valid_o,
  input  logic                tex_req_ready_i,
  output logic [4*M-1:0]      tex_req_data_o,
  input  logic                tex_rsp_valid_i,
  output logic                tex_rsp_ready_o,
  input  logic [4*XB-1:0]     tex_rsp_data_i,

  output logic                out_valid_o,
  input  logic                out_ready_i,
  output logic [OutWidth-1:0] out_data_o,

  output logic                tagged_valid_o,
  output logic [TagBits+S-1:0] tagged_data_o
);

  if (TagBits < 1) begin : g_bad_tag_bits
    $error("dmvr_displace_point: TagBits must be at least 1");
  end

  localparam int unsigned UB = dmvr_displace_pkg::UNIT_BITS;
  localparam int unsigned UF = dmvr_displace_pkg::UNIT_FRAC_BITS;
  localparam int unsigned TB = dmvr_displace_pkg::TEX_COORD_BITS;
  localparam int unsigned LB = dmvr_displace_pkg::LERP_BITS;
  localparam int unsigned WB = dmvr_displace_pkg::BILINEAR_BITS;
  localparam int unsigned XY = dmvr_displace_pkg::HOMOG_XY_FRAC_BITS -
                               dmvr_displace_pkg::SCREEN_FRAC_BITS;
  localparam int unsigned QB = UF + 1;  // q, 0 < q <= 1, u(UF+1).UF: the u and v divisor
  localparam int unsigned TapBits = TB + M + 2;  // coordinate·side - 1/2, signed
  localparam int unsigned IdxBits = TapBits - UF;  // its floor, signed
  // The parts of a sample the second dividers carry beside u and v.
  localparam int unsigned RestBits = S - 2 * TB;

  // ---- the job ----
  logic [SB-1:0]        in_t_num, in_t_den, in_offset_den;
  logic signed [SB-1:0] in_x, in_y;
  logic signed [ON-1:0] in_offset_num;
  logic                 in_offset_on_y, in_vertex, in_first;
  dmvr_displace_pkg::displace_sample_t in_a, in_b;
  logic [TagBits-1:0]   in_tag;
  assign in_t_num       = in_data_i[0 +: SB];
  assign in_t_den       = in_data_i[SB +: SB];
  assign in_x           = in_data_i[2 * SB +: SB];
  assign in_y           = in_data_i[3 * SB +: SB];
  assign in_offset_num  = in_data_i[4 * SB +: ON];
  assign in_offset_den  = in_data_i[4 * SB + ON +: SB];
  assign in_offset_on_y = in_data_i[5 * SB + ON];
  assign in_vertex      = in_data_i[5 * SB + ON + 1];
  assign in_first       = in_data_i[5 * SB + ON + 2];
  assign in_a           = in_data_i[JobBits +: S];
  assign in_b           = in_data_i[JobBits + S +: S];
  assign in_tag         = in_data_i[JobBits + 2 * S +: TagBits];

  // The context FIFO keeps what the interpolation reads: the attributes of a and b, and a's u
  // and v for a vertex.
  typedef struct packed {
    logic signed [HB-1:0] mw;
    logic signed [HB-1:0] mz;
    logic signed [HB-1:0] my;
    logic signed [HB-1:0] mx;
    logic signed [TB-1:0] vq;
    logic signed [TB-1:0] uq;
    logic signed [UB-1:0] q;
    logic signed [UB-1:0] z;
  } attributes_t;
  localparam int unsigned AttrBits = S - 2 * SB - 2 * TB;
  localparam int unsigned CtxBits  = 2 * AttrBits + 2 * TB;

  logic en;  // the front moves
  logic ctx_in_ready, ctx_valid, ctx_pop;
  logic [CtxBits-1:0] ctx_data, ctx_q, ctx;
  attributes_t ctx_a, ctx_b;
  logic signed [TB-1:0] ctx_a_u, ctx_a_v;
  assign {ctx_a_v, ctx_a_u, ctx_b, ctx_a} = ctx;

  // Every job waits while the context FIFO is full, a first job or not: simpler than looking at
  // in_data_i, and the FIFO drains as the jobs already in flight are interpolated.
  assign in_ready_o = en && ctx_in_ready;

  logic [$clog2(CtxDepth + 1)-1:0] unused_ctx_level;
  dmvr_fifo_sync #(
    .Width(CtxBits),
    .Depth(CtxDepth)
  ) u_ctx (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (in_valid_i && in_ready_o && in_first),
    .in_ready_o (ctx_in_ready),
    .in_data_i  ({in_a.v, in_a.u, in_b[2 * SB +: AttrBits], in_a[2 * SB +: AttrBits]}),
    .out_valid_o(ctx_valid),
    .out_ready_i(ctx_pop),
    .out_data_o (ctx_data),
    .level_o    (unused_ctx_level)
  );

  // ---- t = floor(t_num·2^LB / t_den), offset = floor((2N + D) / 2D) ----
  // For N < 0 the offset is -floor((2|N| + D - 1) / 2D): the divider takes magnitudes.
  localparam int unsigned OffsetDividendBits = 2 * SB + 2;
  localparam int unsigned D1Side = 5 + TagBits;
  logic                          in_offset_neg;
  logic [ON-1:0]                 in_offset_mag;
  logic [OffsetDividendBits-1:0] offset_dividend;
  assign in_offset_neg   = in_offset_num[ON-1];
  assign in_offset_mag   = in_offset_neg ? ON'(-in_offset_num) : ON'(in_offset_num);
  assign offset_dividend = {in_offset_mag, 1'b0} + OffsetDividendBits'(in_offset_den) -
                           OffsetDividendBits'(in_offset_neg);

  logic [SB-1:0]      d1_t, d1_offset;
  logic [D1Side-1:0]  d1_side;
  logic [2*SB-1:0]    d1_xy;
  logic [SB-1:0]      unused_d1_t_rem;
  logic [SB:0]        unused_d1_offset_rem;
  logic               unused_d1_t_over, unused_d1_offset_over;

  dmvr_displace_divider #(
    .DividendBits(SB + LB),
    .DivisorBits (SB),
    .QuotBits    (SB),
    .SideWidth   (D1Side)
  ) u_t_divider (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .en_i       (en),
    .dividend_i ({in_t_num, LB'(0)}),
    .divisor_i  (in_t_den),
    .side_i     ({in_tag, in_offset_neg, in_offset_on_y, in_vertex, in_first,
                  in_valid_i && in_ready_o}),
    .quotient_o (d1_t),
    .remainder_o(unused_d1_t_rem),
    .overflow_o (unused_d1_t_over),
    .side_o     (d1_side)
  );

  dmvr_displace_divider #(
    .DividendBits(OffsetDividendBits),
    .DivisorBits (SB + 1),
    .QuotBits    (SB),
    .SideWidth   (2 * SB)
  ) u_offset_divider (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .en_i       (en),
    .dividend_i (offset_dividend),
    .divisor_i  ({in_offset_den, 1'b0}),
    .side_i     ({in_y, in_x}),
    .quotient_o (d1_offset),
    .remainder_o(unused_d1_offset_rem),
    .overflow_o (unused_d1_offset_over),
    .side_o     (d1_xy)
  );

  logic               d1_valid, d1_first, d1_vertex, d1_on_y, d1_neg;
  logic [TagBits-1:0] d1_tag;
  assign {d1_tag, d1_neg, d1_on_y, d1_vertex, d1_first, d1_valid} = d1_side;
  // A first job takes its context from the FIFO's head, and keeps it for the jobs after it.
  assign ctx_pop = en && d1_valid && d1_first;
  assign ctx     = d1_first ? ctx_data : ctx_q;
  always_ff @(posedge clk_i) begin
    if (ctx_pop) ctx_q <= ctx_data;
  end

  // ---- interpolation at t ----
  logic signed [SB:0]   offset;
  logic signed [SB-1:0] d1_x, d1_y;
  dmvr_displace_pkg::displace_sample_t lerp_d;
  assign offset = d1_neg ? -$signed({1'b0, d1_offset}) : $signed({1'b0, d1_offset});
  assign d1_x   = d1_xy[0 +: SB];
  assign d1_y   = d1_xy[SB +: SB];

  // Field by field, each lerp in the package's 64 bits and cut to its field (between a and b).
  always_comb begin
    logic signed [63:0] t;
    t         = 64'(d1_t[LB:0]);
    lerp_d.sx = d1_on_y ? d1_x : SB'(d1_x + offset);
    lerp_d.sy = d1_on_y ? SB'(d1_y + offset) : d1_y;
    lerp_d.z  = UB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.z), 64'(ctx_b.z), t));
    lerp_d.q  = UB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.q), 64'(ctx_b.q), t));
    lerp_d.uq = TB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.uq), 64'(ctx_b.uq), t));
    lerp_d.vq = TB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.vq), 64'(ctx_b.vq), t));
    lerp_d.mx = HB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.mx), 64'(ctx_b.mx), t));
    lerp_d.my = HB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.my), 64'(ctx_b.my), t));
    lerp_d.mz = HB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.mz), 64'(ctx_b.mz), t));
    lerp_d.mw = HB'(dmvr_displace_pkg::displace_lerp(64'(ctx_a.mw), 64'(ctx_b.mw), t));
    // A vertex keeps its own texture coordinates; the others come from the dividers.
    lerp_d.u  = ctx_a_u;
    lerp_d.v  = ctx_a_v;
  end

  dmvr_displace_pkg::displace_sample_t lerp_q;
  logic               lerp_valid_q, lerp_vertex_q;
  logic [TagBits-1:0] lerp_tag_q;
  always_ff @(posedge clk_i) begin
    if (en) begin
      lerp_q        <= lerp_d;
      lerp_vertex_q <= d1_vertex;
      lerp_tag_q    <= d1_tag;
    end
  end
  always_ff @(posedge clk_i) begin
    if (rst_i) lerp_valid_q <= 1'b0;
    else if (en) lerp_valid_q <= d1_valid;
  end

  dmvr_displace_pkg::displace_sample_t lerp_tagged;  // the tagged_* sample after interpolation
  always_comb begin
    lerp_tagged   = lerp_q;
    lerp_tagged.u = lerp_q.uq;
    lerp_tagged.v = lerp_q.vq;
  end

  // ---- u = floor(u·q·2^UF / q), v likewise, on magnitudes ----
  localparam int unsigned TexDividendBits = TB - 1 + UF;
  localparam int unsigned D2Side = 2 + 2 * TB + TagBits;
  logic [TB-2:0]       uq_mag, vq_mag;
  logic [RestBits-1:0] lerp_rest;
  assign uq_mag    = lerp_q.uq[TB-1] ? (TB - 1)'(-lerp_q.uq) : (TB - 1)'(lerp_q.uq);
  assign vq_mag    = lerp_q.vq[TB-1] ? (TB - 1)'(-lerp_q.vq) : (TB - 1)'(lerp_q.vq);
  assign lerp_rest = lerp_q[RestBits-1:0];

  logic [UB-1:0]       du_quot, dv_quot;
  logic [QB-1:0]       du_rem, dv_rem;
  logic                du_over, dv_over;
  logic [RestBits-1:0] d2_rest;
  logic [D2Side-1:0]   d2_side;

  dmvr_displace_divider #(
    .DividendBits(TexDividendBits),
    .DivisorBits (QB),
    .QuotBits    (UB),
    .SideWidth   (RestBits)
  ) u_u_divider (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .en_i       (en),
    .dividend_i ({uq_mag, UF'(0)}),
    .divisor_i  (lerp_q.q[QB-1:0]),
    .side_i     (lerp_rest),
    .quotient_o (du_quot),
    .remainder_o(du_rem),
    .overflow_o (du_over),
    .side_o     (d2_rest)
  );

  dmvr_displace_divider #(
    .DividendBits(TexDividendBits),
    .DivisorBits (QB),
    .QuotBits    (UB),
    .SideWidth   (D2Side)
  ) u_v_divider (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .en_i       (en),
    .dividend_i ({vq_mag, UF'(0)}),
    .divisor_i  (lerp_q.q[QB-1:0]),
    .side_i     ({lerp_tag_q, lerp_vertex_q, lerp_q.v, lerp_q.u, lerp_valid_q}),
    .quotient_o (dv_quot),
    .remainder_o(dv_rem),
    .overflow_o (dv_over),
    .side_o     (d2_side)
  );

  logic               d2_valid, d2_vertex;
  logic [TB-1:0]      d2_vertex_u, d2_vertex_v;
  logic [TagBits-1:0] d2_tag;
  dmvr_displace_pkg::displace_sample_t d2_sample;  // u and v still to choose
  assign {d2_tag, d2_vertex, d2_vertex_v, d2_vertex_u, d2_valid} = d2_side;
  assign d2_sample = {d2_vertex_v, d2_vertex_u, d2_rest};

  // floor(±m / q) saturated to UB bits, from the magnitude's quotient and remainder.
  function automatic logic signed [TB-1:0] divided(input logic negative,
                                                   input logic [UB-1:0] quotient,
                                                   input logic remainder_nonzero,
                                                   input logic overflow);
    logic [UB:0] magnitude;
    if (!negative) begin
      divided = (overflow || quotient[UB-1]) ? TB'((1 << (UB - 1)) - 1) : TB'(quotient);
    end else begin
      magnitude = {1'b0, quotient} + (UB + 1)'(remainder_nonzero);
      divided = (overflow || magnitude > (UB + 1)'(1 << (UB - 1))) ? -(TB'(1 << (UB - 1))) :
                TB'(-magnitude);
    end
  endfunction

  // ---- taps: floor(c·side - 1/2) wrapped or clamped, the weight its fraction's top WB bits ----
  typedef struct packed {
    logic [M-1:0]  i1;
    logic [M-1:0]  i0;
    logic [WB-1:0] weight;
  } taps_t;

  // |c| below 5.5 units (a span's end unwrapped once more), so the tap lies within
  // -5.5·side - 1 and 5.5·side: plus 6·side it is at least 0 and below 16·side, where four
  // conditional subtractions of 8, 4, 2 and 1 sides wrap it.
  function automatic taps_t taps(input logic signed [TB-1:0] c, input logic [M:0] side,
                                 input logic wrap);
    logic signed [TapBits-1:0] x;
    logic signed [IdxBits-1:0] i, i_next, last, r;
    logic [M-1:0]              i0, i1;
    x = TapBits'(c) * $signed({1'b0, side}) - TapBits'(1 << (UF - 1));
    i = IdxBits'(x >>> UF);
    last = IdxBits'({1'b0, side}) - IdxBits'(1);
    if (wrap) begin
      r = i + IdxBits'(6) * IdxBits'({1'b0, side});
      for (int k = 3; k >= 0; k--) begin
        if (r >= IdxBits'({1'b0, side}) <<< k) r = r - (IdxBits'({1'b0, side}) <<< k);
      end
      i0 = M'(r);
      i1 = r == last ? '0 : M'(r + IdxBits'(1));
    end else begin
      i_next = i + IdxBits'(1);
      i0 = i < 0 ? '0 : i > last ? M'(last) : M'(i);
      i1 = i_next < 0 ? '0 : i_next > last ? M'(last) : M'(i_next);
    end
    // Yosys 0.23 cannot assign a field of a function's struct result: the whole at once.
    taps = {i1, i0, x[UF-1 -: WB]};
  endfunction

  dmvr_displace_pkg::displace_sample_t taps_d;
  taps_t   tu_d, tv_d;
  always_comb begin
    taps_d = d2_sample;
    if (!d2_vertex) begin
      taps_d.u = perspective_i ? divided(d2_sample.uq[TB-1], du_quot, du_rem != '0, du_over) :
                 d2_sample.uq;
      taps_d.v = perspective_i ? divided(d2_sample.vq[TB-1], dv_quot, dv_rem != '0, dv_over) :
                 d2_sample.vq;
    end
    tu_d = taps(taps_d.u, map_width_i, wrap_u_i);
    tv_d = taps(taps_d.v, map_height_i, 1'b0);
  end

  dmvr_displace_pkg::displace_sample_t taps_q;
  taps_t              tu_q, tv_q;
  logic [TagBits-1:0] taps_tag_q;
  logic               taps_valid_q;
  always_ff @(posedge clk_i) begin
    if (en) begin
      taps_q     <= taps_d;
      tu_q       <= tu_d;
      tv_q       <= tv_d;
      taps_tag_q <= d2_tag;
    end
  end
  always_ff @(posedge clk_i) begin
    if (rst_i) taps_valid_q <= 1'b0;
    else if (en) taps_valid_q <= d2_valid;
  end

  // ---- the request and the pending point ----
  localparam int unsigned PendBits = S + 2 * WB + TagBits;
  logic req_in_ready, pend_in_ready, push;
  assign push = taps_valid_q && req_in_ready && pend_in_ready;
  assign en   = !taps_valid_q || (req_in_ready && pend_in_ready);

  logic tag_after_division;
  assign tag_after_division = perspective_i && wrap_u_i;
  assign tagged_valid_o = tag_after_division ? push && taps_tag_q != '0 :
                                               en && lerp_valid_q && lerp_tag_q != '0;
  assign tagged_data_o  = tag_after_division ? {taps_tag_q, taps_q} : {lerp_tag_q, lerp_tagged};

  logic [$clog2(PendDepth + 1)-1:0] unused_req_level, unused_pend_level;
  dmvr_fifo_sync #(
    .Width(4 * M),
    .Depth(PendDepth)
  ) u_req (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (push),
    .in_ready_o (req_in_ready),
    .in_data_i  ({tv_q.i1, tv_q.i0, tu_q.i1, tu_q.i0}),
    .out_valid_o(tex_req_valid_o),
    .out_ready_i(tex_req_ready_i),
    .out_data_o (tex_req_data_o),
    .level_o    (unused_req_level)
  );

  logic                pend_valid, skid_in_ready;
  logic [PendBits-1:0] pend_data;
  dmvr_fifo_sync #(
    .Width(PendBits),
    .Depth(PendDepth)
  ) u_pend (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (push),
    .in_ready_o (pend_in_ready),
    .in_data_i  ({taps_tag_q, tv_q.weight, tu_q.weight, taps_q}),
    .out_valid_o(pend_valid),
    .out_ready_i(tex_rsp_valid_i && skid_in_ready),
    .out_data_o (pend_data),
    .level_o    (unused_pend_level)
  );
  assign tex_rsp_ready_o = pend_valid && skid_in_ready;

  // ---- bilinear filter and displacement ----
  dmvr_displace_pkg::displace_sample_t pend_sample;
  logic [WB-1:0]      pend_wu, pend_wv;
  logic [TagBits-1:0] pend_tag;
  assign {pend_tag, pend_wv, pend_wu, pend_sample} = pend_data;

  logic signed [63:0] d;
  logic [4*HB-1:0]    point;
  assign d = dmvr_displace_pkg::displace_bilinear(
      64'(tex_rsp_data_i[0 +: XB]), 64'(tex_rsp_data_i[XB +: XB]),
      64'(tex_rsp_data_i[2 * XB +: XB]), 64'(tex_rsp_data_i[3 * XB +: XB]), 64'(pend_wu),
      64'(pend_wv));
  // Each component from the base point B = (sx·2^XY, sy·2^XY, z, 1) towards Q's.
  assign point[0 +: HB] = HB'(dmvr_displace_pkg::displace_component(
      64'(pend_sample.sx) <<< XY, 64'(pend_sample.mx), d));
  assign point[HB +: HB] = HB'(dmvr_displace_pkg::displace_component(
      64'(pend_sample.sy) <<< XY, 64'(pend_sample.my), d));
  assign point[2 * HB +: HB] = HB'(dmvr_displace_pkg::displace_component(
      64'(pend_sample.z), 64'(pend_sample.mz), d));
  assign point[3 * HB +: HB] = HB'(dmvr_displace_pkg::displace_component(
      64'(1) <<< UF, 64'(pend_sample.mw), d));

  dmvr_skid_buffer #(
    .Width(OutWidth)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (pend_valid && tex_rsp_valid_i),
    .in_ready_o (skid_in_ready),
    .in_data_i  ({pend_tag, point, pend_sample}),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

  // Of a context, the job gives the screen position, and b's u and v are never needed.
  logic unused;
  assign unused = ^{in_a.sx, in_a.sy, in_b.sx, in_b.sy, in_b.u, in_b.v, unused_ctx_level,
                    unused_d1_t_rem, unused_d1_offset_rem, unused_d1_t_over,
                    unused_d1_offset_over, d1_t[SB-1:LB+1], unused_req_level,
                    unused_pend_level};

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  RspHold: assert property (@(posedge clk_i) disable iff (rst_i)
             tex_rsp_valid_i && !tex_rsp_ready_o |=> tex_rsp_valid_i &&
                                                     $stable(tex_rsp_data_i));
  // A first job reaches the interpolation after its context entered the FIFO.
  ContextThere: assert property (@(posedge clk_i) disable iff (rst_i)
                  d1_valid && d1_first |-> ctx_valid);
`endif

endmodule

`default_nettype wire
