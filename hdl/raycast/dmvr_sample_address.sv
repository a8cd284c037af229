// dmvr_sample_address: sample positions to memory requests and interpolation beats, each ray
//   slot's in order (the compositing buffer of chapter 6: rays overtake each other).
//   Latency   : L + 4 cycles from a sample in to its beat out, for a memory that answers L
//               cycles after it takes the request (an empty beat: 3 cycles); one sample per
//               cycle while 2^TagBits >= L + 2
//   Interfaces: smp_* samples (valid/ready), req_* memory requests (valid/ready), rsp_* memory
//               responses in any order (valid/ready, always ready), out_* dmvr_interpolate's
//               input beats (valid/ready), outstanding_o, wait_slot_o, wait_req_o statistics
//   Model     : cpp_model/include/dmvr/fixed/sample_address.h  dmvr::address_sample(),
//               dmvr::neighbour_box() with cpp_model/include/dmvr/fixed/pipeline.h
//               dmvr::VoxelMemory::read_neighbours() for the words   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_sample_address.cpp
// Purpose: docs/interfaces.md §8.3 and the `sample`, `mem_req`, `mem_rsp` and side-band
//   streams of §8.8, with F = POS_FRAC, W = WEIGHT_BITS, PX = DIM_BITS + F, CTL = 3 + RayBits.
//   smp_data_i, LSB first: pos x, y, z [PX each, unsigned, 0 <= p_i <= (n_i - 1)·2^F], ctl
//   [CTL] (bit 0 first, bit 1 last, bit 2 empty, bits [3 +: RayBits] ray). An empty beat (a
//   ray without samples) has no position: it sends no request.
//   req_data_o, LSB first: tag [TagBits], base x, y, z [DIM_BITS each] (base_i = p_i >> F),
//   level [4] (0: the pyramid level of multiresolution antialiasing, not implemented yet).
//   rsp_data_i, LSB first: tag [TagBits] (of an outstanding request), the eight 32-bit voxel
//   words in the order dx + 2·dy + 4·dz (the memory clamps each index to n - 1).
//   out_data_o, LSB first: w_x, w_y, w_z [W+1 each] (u(W+1).W, = (p_i mod 2^F) >> (F - W),
//   so the top bit is 0), the eight words of the sample's response [8 x 32], ctl [CTL]
//   unchanged.
//   The beats of one ray slot (ctl's ray mod RaySlots; all beats when RaySlots = 1) leave in the
//   order they came in, whatever order the responses take; a beat of another ray slot whose
//   words are there (or an empty beat, which waits for none) may pass them. For an empty beat
//   only ctl is defined (the weights are those of its position bits, the words are whatever
//   its slot held).
//   outstanding_o [TagBits+1]: slots in use. wait_slot_o, wait_req_o [CountBits] (wrapping,
//   reset 0): cycles in which a sample waited at the input for a free slot (every slot
//   allocated), or for room in the request buffer (memory back-pressure).
// Structure: smp_* enters an input skid buffer (so smp_ready_o is a flop). The reorder buffer
//   has 2^TagBits slots; a slot's index is the tag of its request. Taking a sample (when a slot
//   is free, the lowest, or the one read out frees at this edge, and the request skid buffer
//   has room) writes weights and ctl into the side RAM at that slot, puts {tag, base, level}
//   into the request skid buffer (req_* is its output), and links the slot to the youngest
//   slot in use of its ray slot (its predecessor). The slot stays reserved until its beat
//   leaves (its credit): a taken sample always has room for its response and nothing
//   deadlocks. A response writes its words into the word RAM at its tag and marks the slot
//   filled; an empty beat's slot is filled when it is taken. A filled slot without a
//   predecessor (round robin from the last one read out; a choice the output skid buffer
//   refuses is held) is read (both RAMs read asynchronously: distributed RAM) into the output
//   skid buffer whenever that has room, and freed, releasing its successor. rsp_ready_o is 1: a
//   response always has its slot. A ray slot's consecutive rays are one chain, so a terminated
//   ray's late beats still come before its slot's next ray (dmvr_composite drops them).
//   A slot lives L + 2 cycles (taken, request out, L, filled, read out), hence the figure above.
`default_nettype none

module dmvr_sample_address #(
  parameter  int unsigned RayBits   = 8,
  parameter  int unsigned TagBits   = 4,   // 2^TagBits reorder-buffer slots
  parameter  int unsigned RaySlots  = 1,   // rays in flight (a power of 2): ctl's ray slot
  parameter  int unsigned CountBits = 32,  // wait_slot_o, wait_req_o
  // Derived, do not override: the stream widths.
  localparam int unsigned DimBits   = dmvr_fixed_pkg::DIM_BITS,
  localparam int unsigned F         = dmvr_fixed_pkg::POS_FRAC,
  localparam int unsigned W         = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned PX        = DimBits + F,
  localparam int unsigned CtlWidth  = 3 + RayBits,
  localparam int unsigned LevelBits = 4,   // mem_req's level field (§8.8)
  localparam int unsigned WordBits  = 32,  // a voxel word (§8.4)
  localparam int unsigned SmpWidth  = 3 * PX + CtlWidth,
  localparam int unsigned ReqWidth  = TagBits + 3 * DimBits + LevelBits,
  localparam int unsigned RspWidth  = TagBits + 8 * WordBits,
  localparam int unsigned OutWidth  = 3 * (W + 1) + 8 * WordBits + CtlWidth
) (
  input  logic                 clk_i,
  input  logic                 rst_i,

  input  logic                 smp_valid_i,
  output logic                 smp_ready_o,
  input  logic [SmpWidth-1:0]  smp_data_i,

  output logic                 req_valid_o,
  input  logic                 req_ready_i,
  output logic [ReqWidth-1:0]  req_data_o,

  input  logic                 rsp_valid_i,
  output logic                 rsp_ready_o,
  input  logic [RspWidth-1:0]  rsp_data_i,

  output logic                 out_valid_o,
  input  logic                 out_ready_i,
  output logic [OutWidth-1:0]  out_data_o,

  output logic [TagBits:0]     outstanding_o,
  output logic [CountBits-1:0] wait_slot_o,
  output logic [CountBits-1:0] wait_req_o
);

  if (TagBits < 1 || TagBits > 10) begin : g_bad_tag_bits
    $error("dmvr_sample_address: TagBits must be 1..10");
  end
  if (RayBits < 1) begin : g_bad_ray_bits
    $error("dmvr_sample_address: RayBits must be >= 1");
  end
  if (RaySlots < 1 || (RaySlots & (RaySlots - 1)) != 0 || $clog2(RaySlots) > RayBits) begin
      : g_bad_ray_slots
    $error("dmvr_sample_address: RaySlots must be a power of 2, at most 2^RayBits");
  end
  if (CountBits < 1 || CountBits > 64) begin : g_bad_count_bits
    $error("dmvr_sample_address: CountBits must be 1..64");
  end
  if (W > F) begin : g_bad_formats
    $error("dmvr_sample_address: needs WEIGHT_BITS <= POS_FRAC");
  end

  localparam int unsigned Slots     = 1 << TagBits;
  localparam int unsigned SideWidth = 3 * W + CtlWidth;  // side RAM: weights (W bits) and ctl
  localparam int unsigned EmptyBit  = 2;                 // in ctl

  // ---- Input skid buffer: smp_ready_o from a flop ----
  logic                in_valid, in_ready;
  logic [SmpWidth-1:0] in_data;

  dmvr_skid_buffer #(
    .Width(SmpWidth)
  ) u_in (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (smp_valid_i),
    .in_ready_o (smp_ready_o),
    .in_data_i  (smp_data_i),
    .out_valid_o(in_valid),
    .out_ready_i(in_ready),
    .out_data_o (in_data)
  );

  // The sample split: base = integer part, weight = the fraction's top W bits (truncation).
  logic [3*DimBits-1:0] in_base;
  logic [3*W-1:0]       in_weight;
  logic [CtlWidth-1:0]  in_ctl;
  logic                 in_empty;
  for (genvar a = 0; a < 3; a++) begin : g_split
    logic [PX-1:0] p;
    logic          unused_low;
    assign p = in_data[a * PX +: PX];
    assign in_base[a * DimBits +: DimBits] = p[F +: DimBits];
    assign in_weight[a * W +: W]           = p[F - W +: W];
    if (F > W) begin : g_dropped
      assign unused_low = ^p[F - W - 1:0];  // below the weight: truncated away
    end else begin : g_none_dropped
      assign unused_low = 1'b0;
    end
  end
  assign in_ctl   = in_data[3 * PX +: CtlWidth];
  assign in_empty = in_ctl[EmptyBit];

  // ---- Reorder buffer state (control: reset) ----
  // A slot's chain is its beat's ray slot (ctl's ray, low SlotBits bits): a chain's beats leave
  // in arrival order, and a slot waits while its predecessor in the chain (pred_q) is in.
  localparam int unsigned SlotBits = $clog2(RaySlots);
  localparam int unsigned ChainW   = RaySlots > 1 ? SlotBits : 1;
  logic [TagBits:0]   count_q;
  logic [Slots-1:0]   used_q, filled_q, waits_q, youngest_q;
  logic [Slots-1:0]   used_d, filled_d, waits_d, youngest_d, ready_slot;
  logic [TagBits-1:0] pred_q [Slots];
  logic [ChainW-1:0]  chain_q [Slots];
  logic               hold_q;             // the output's choice, refused last cycle, holds
  logic [TagBits-1:0] hold_idx_q, last_q;  // that choice; the slot read out last
  logic [CountBits-1:0] wait_slot_q, wait_req_q;

  logic               req_in_ready;      // the request skid buffer has room
  logic               out_in_ready;      // the output skid buffer has room
  logic               any_ready, pop, any_free, slot_ok, take, send, has_pred, pred_pops;
  logic [TagBits-1:0] rsp_tag, pick_idx, pop_idx, free_idx, take_idx, pred_idx;
  logic [ChainW-1:0]  in_chain;

  assign rsp_tag    = rsp_data_i[0 +: TagBits];
  assign in_chain   = RaySlots > 1 ? ChainW'(in_ctl[3 +: ChainW]) : '0;
  assign any_ready  = hold_q | (|ready_slot);
  assign pop_idx    = hold_q ? hold_idx_q : pick_idx;
  assign pop        = any_ready & out_in_ready;
  assign slot_ok    = any_free | pop;      // the slot read out frees at this edge
  assign take_idx   = any_free ? free_idx : pop_idx;
  assign take       = in_valid & slot_ok & (in_empty | req_in_ready);
  assign send       = take & ~in_empty;
  assign in_ready   = slot_ok & (in_empty | req_in_ready);
  assign rsp_ready_o = 1'b1;
  assign pred_pops  = pop & has_pred & pop_idx == pred_idx;

  // The first slot after the last one read out that may leave (filled, nothing of its chain
  // before it: round robin, so none waits for ever); the lowest free slot; the chain's
  // youngest slot in use, the taken beat's predecessor.
  always_comb begin
    pick_idx = last_q;
    free_idx = '0;
    any_free = 1'b0;
    pred_idx = '0;
    has_pred = 1'b0;
    for (int i = Slots; i >= 1; i--) begin  // the last match, the nearest after last_q, wins
      if (ready_slot[TagBits'(last_q + TagBits'(i))]) pick_idx = TagBits'(last_q + TagBits'(i));
    end
    for (int i = Slots - 1; i >= 0; i--) begin
      if (!used_q[i]) begin
        free_idx = TagBits'(i);
        any_free = 1'b1;
      end
    end
    for (int i = 0; i < Slots; i++) begin
      if (used_q[i] && youngest_q[i] && chain_q[i] == in_chain) begin
        pred_idx = TagBits'(i);
        has_pred = 1'b1;
      end
    end
  end

  // Per slot, by priority: taken now (filled at once if empty), answered now, read out now.
  // (Written per slot: with variable-index assignments to filled_d in one always_comb, the
  // Yosys 0.23 xc7 netlist never set a filled bit while the RTL was right.)
  for (genvar i = 0; i < Slots; i++) begin : g_slot
    logic taken, left;
    assign taken         = take && take_idx == TagBits'(i);
    assign left          = pop && pop_idx == TagBits'(i);
    assign ready_slot[i] = used_q[i] && filled_q[i] && !waits_q[i];
    always_comb begin
      used_d[i]     = taken || (used_q[i] && !left);
      youngest_d[i] = taken || (youngest_q[i] && !(take && has_pred && pred_idx == TagBits'(i)));
      if (taken) filled_d[i] = in_empty;
      else if (rsp_valid_i && rsp_tag == TagBits'(i)) filled_d[i] = 1'b1;
      else if (left) filled_d[i] = 1'b0;
      else filled_d[i] = filled_q[i];
      if (taken) waits_d[i] = has_pred && !pred_pops;
      else waits_d[i] = waits_q[i] && !(pop && pop_idx == pred_q[i]);
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      count_q     <= '0;
      used_q      <= '0;
      filled_q    <= '0;
      waits_q     <= '0;
      youngest_q  <= '0;
      hold_q      <= 1'b0;
      last_q      <= '0;
      wait_slot_q <= '0;
      wait_req_q  <= '0;
    end else begin
      count_q    <= count_q + (TagBits + 1)'(take) - (TagBits + 1)'(pop);
      used_q     <= used_d;
      filled_q   <= filled_d;
      waits_q    <= waits_d;
      youngest_q <= youngest_d;
      hold_q     <= any_ready & ~out_in_ready;
      if (pop) last_q <= pop_idx;
      if (in_valid && !slot_ok) begin
        wait_slot_q <= wait_slot_q + CountBits'(1);
      end else if (in_valid && !in_empty && !req_in_ready) begin
        wait_req_q <= wait_req_q + CountBits'(1);
      end
    end
  end
  always_ff @(posedge clk_i) begin
    hold_idx_q <= pop_idx;
    if (take) begin
      pred_q[take_idx]  <= pred_idx;
      chain_q[take_idx] <= in_chain;
    end
  end

  // ---- Slot storage: two simple dual-port RAMs, write at the edge, read asynchronously ----
  logic [SideWidth-1:0]    side_mem_q [0:Slots-1];   // weights and ctl, written when taken
  logic [8*WordBits-1:0]   word_mem_q [0:Slots-1];   // the response's words
  logic [SideWidth-1:0]    out_side;
  logic [8*WordBits-1:0]   out_words;

  always_ff @(posedge clk_i) begin
    if (take) side_mem_q[take_idx] <= {in_ctl, in_weight};
  end
  always_ff @(posedge clk_i) begin
    if (rsp_valid_i) word_mem_q[rsp_tag] <= rsp_data_i[TagBits +: 8 * WordBits];
  end
  assign out_side  = side_mem_q[pop_idx];
  assign out_words = word_mem_q[pop_idx];

  // ---- Request skid buffer: req_* from flops ----
  logic [ReqWidth-1:0] req_d;
  assign req_d = {LevelBits'(0), in_base, take_idx};

  dmvr_skid_buffer #(
    .Width(ReqWidth)
  ) u_req (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (send),
    .in_ready_o (req_in_ready),
    .in_data_i  (req_d),
    .out_valid_o(req_valid_o),
    .out_ready_i(req_ready_i),
    .out_data_o (req_data_o)
  );

  // ---- Output: the head slot into the output skid buffer ----
  logic [OutWidth-1:0] out_d;
  for (genvar a = 0; a < 3; a++) begin : g_out_weight
    assign out_d[a * (W + 1) +: W + 1] = {1'b0, out_side[a * W +: W]};
  end
  assign out_d[3 * (W + 1) +: 8 * WordBits]            = out_words;
  assign out_d[3 * (W + 1) + 8 * WordBits +: CtlWidth] = out_side[3 * W +: CtlWidth];

  dmvr_skid_buffer #(
    .Width(OutWidth)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (any_ready),
    .in_ready_o (out_in_ready),
    .in_data_i  (out_d),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

  assign outstanding_o = count_q;
  assign wait_slot_o   = wait_slot_q;
  assign wait_req_o    = wait_req_q;

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            smp_valid_i && !smp_ready_o |=> smp_valid_i && $stable(smp_data_i));
  // rsp_ready_o is always 1, so a response is never held; it must name a slot that waits for
  // its words: in use, not an empty beat's, not answered yet.
  RspTag: assert property (@(posedge clk_i) disable iff (rst_i)
            rsp_valid_i |-> used_q[rsp_tag] && !filled_q[rsp_tag]);
  // The unit's promises to its sinks.
  ReqHold: assert property (@(posedge clk_i) disable iff (rst_i)
             req_valid_o && !req_ready_i |=> req_valid_o && $stable(req_data_o));
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
  CountBound: assert property (@(posedge clk_i) disable iff (rst_i)
                count_q <= (TagBits + 1)'(Slots));
`endif

endmodule

`default_nettype wire
