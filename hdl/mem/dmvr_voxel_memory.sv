// dmvr_voxel_memory: the RPU's memory port on SDRAM memories with cubic addressing, in the
// organisation cubic8 (eight memories of 32-bit words), dimm4 (four DIMMs of 64-bit words) or
// cubic64 (64 memories of 32-bit words), or on eight memories with the linear-addressing
// baseline (linear).
//   Latency   : a sample whose words hit open rows leaves rsp CL + 8 cycles after its
//               request moved; one sample per cycle while every memory hits
//   Interfaces: req_* / rsp_* the memory port (mem_req, mem_rsp), wr_* the host's word writes,
//               sd_* the SDRAMs' pins (memory m at bits m·W), cfg_* timing, layout and
//               the address FIFOs' limit and the word caches' enable, per-memory counters,
//               ready_o, organisation_o
//   Model     : cpp_model/include/dmvr/fixed/voxel_layout.h  dmvr::VoxelLayout (where each
//               word lives) with sim/mem's dmvr::sim::Sdram; responses equal
//               dmvr::VoxelMemory::read_neighbours()
//   Test      : tests/unit/mem/test_dmvr_voxel_memory.cpp
// Purpose: docs/interfaces.md §10.4. A request {tag, base x, y, z, level} reads, in cubic8, the
// word of base + d from memory m = (x&1) | (y&1)<<1 | (z&1)<<2 of base + d, for each d: exactly
// one word per memory, at local coordinates (base + d) >> 1; in dimm4 (Organisation 1) the word
// at x of DIMM (y&1) | (z&1)<<1 of base + (0, dy, dz), holding v(x) low and v(x + 1) high, at
// local coordinates (x, (y + dy) >> 1, (z + dz) >> 1); in cubic64 (Organisation 2) from the eight
// memories m = (x&3) | (y&3)<<2 | (z&3)<<4 of base + d, at (base + d) >> 2, the other 56 idle.
// Words lie in blocks of 8x8x8 (one row),
// column lx&7 | (ly&7)<<3 | (lz&7)<<6, block (bx, by, bz) = local >> 3 mapped to bank and row by
// cfg_bank_map_i (0 linear: i = bx + cfg_blocks_x·(by + cfg_blocks_y·bz), bank i mod 4, row
// i div 4; 1 xy: bank (bx&1) | (by&1)<<1, row (bx>>1) + ⌈cfg_blocks_x/2⌉·((by>>1) +
// ⌈cfg_blocks_y/2⌉·bz)). In linear (Organisation 3) word i = x + X·(y + Y·z) of the stored
// volume (X, Y = cfg_blocks_x/y, here words per line and lines per slice) lies in memory i & 7
// at word j = i >> 3: column j & 511, bank (j >> 9) & 3, row j >> 11; two to four of a sample's
// words may share a memory, so the sample is issued in passes, one word per memory each, and
// its response collected in as many (at best one sample per pass count of cycles). The host
// writes the stored volume (one voxel more per axis, a copy of the last) word by word:
// wr_data_i = memory [6], bank, row, column, word [32 or 64]; a write
// goes before a waiting read, the host writes only while no frame runs, and a write to a memory
// the organisation lacks is dropped (an assertion in simulation). Per memory an address
// FIFO (AddrDepth) before its dmvr_sdram_ctrl, whose response FIFO is the voxel FIFO
// (VoxelDepth); a response leaves when all its memories have the sample's word, the voxels
// permuted into the order dx + 2·dy + 4·dz. A sample goes in only while every address FIFO it
// reads from, less the word it passes on in that cycle, holds fewer than cfg_addr_limit_i words
// (1..AddrDepth; 1 all but removes the FIFOs: the memories run nearly in step, one sample per
// cycle while all hit). With cfg_cache_i set, each memory's word cache (CacheWords words, fully
// associative, the oldest replaced, emptied by a host write) serves the reads it holds without
// the SDRAM; cache_hits_o counts them.
`default_nettype none

module dmvr_voxel_memory #(
  parameter  int unsigned Organisation = 0,  // 0 cubic8, 1 dimm4, 2 cubic64, 3 linear
  parameter  int unsigned DimBits    = dmvr_fixed_pkg::DIM_BITS,
  parameter  int unsigned TagBits    = 4,
  // Public: the harness checks its mirrors (sim::kAddressFifoDepth, sim::kCacheWords) at build.
  parameter  int unsigned AddrDepth /*verilator public*/ = 8,
  parameter  int unsigned VoxelDepth = 8,
  parameter  int unsigned TagDepth   = 32,  // samples between request and response; more than
                                            // AddrDepth + VoxelDepth + 2 never stalls on it
  parameter  int unsigned CacheWords /*verilator public*/ = 4,  // per memory, 0 or 2^k
  localparam int unsigned BankBits   = 2,
  localparam int unsigned RowBits    = 12,
  localparam int unsigned ColBits    = 9,
  localparam int unsigned Dimm       = (Organisation == 1) ? 1 : 0,  // voxel pairs in x
  localparam int unsigned Cubic64    = (Organisation == 2) ? 1 : 0,
  localparam int unsigned Linear     = (Organisation == 3) ? 1 : 0,
  localparam int unsigned PhaseBits  = 1 + Cubic64,  // log2 of the interleave per axis
  // The layout's extent per axis: blocks of a memory's grid (dimm4's x has twice as many), or
  // in linear the stored volume's words.
  localparam int unsigned BlockBits  = (Linear != 0) ? DimBits + 1
                                                     : DimBits - 2 - PhaseBits + Dimm,
  localparam int unsigned Memories   = (Cubic64 != 0) ? 64 : 8 >> Dimm,
  localparam int unsigned WordBits   = 32 << Dimm,
  localparam int unsigned MemoryBits = 6,  // the memory field of a host write
  localparam int unsigned ReqWidth   = TagBits + 3 * DimBits + 4,
  localparam int unsigned RspWidth   = TagBits + 8 * 32,
  localparam int unsigned WrWidth    = MemoryBits + BankBits + RowBits + ColBits + WordBits,
  localparam int unsigned TBits      = 4,
  localparam int unsigned LevelBits  = $clog2(AddrDepth + 1)
) (
  input  logic                           clk_i,
  input  logic                           rst_i,

  input  logic [1:0]                     cfg_cas_latency_i,
  input  logic [TBits-1:0]               cfg_t_rcd_i,
  input  logic [TBits-1:0]               cfg_t_rp_i,
  input  logic [TBits-1:0]               cfg_t_ras_i,
  input  logic [TBits-1:0]               cfg_t_rc_i,
  input  logic [TBits-1:0]               cfg_t_rrd_i,
  input  logic [TBits-1:0]               cfg_t_wr_i,
  input  logic [TBits-1:0]               cfg_t_rfc_i,
  input  logic [TBits-1:0]               cfg_t_mrd_i,
  input  logic [15:0]                    cfg_t_refi_i,
  input  logic [15:0]                    cfg_t_init_i,
  input  logic                           cfg_bank_map_i,
  input  logic [BlockBits-1:0]           cfg_blocks_x_i,
  input  logic [BlockBits-1:0]           cfg_blocks_y_i,
  input  logic [LevelBits-1:0]           cfg_addr_limit_i,
  input  logic                           cfg_cache_i,  // the word caches serve repeated reads

  input  logic                           req_valid_i,
  output logic                           req_ready_o,
  input  logic [ReqWidth-1:0]            req_data_i,

  output logic                           rsp_valid_o,
  input  logic                           rsp_ready_i,
  output logic [RspWidth-1:0]            rsp_data_o,

  input  logic                           wr_valid_i,
  output logic                           wr_ready_o,
  input  logic [WrWidth-1:0]             wr_data_i,

  output logic [Memories-1:0]            sd_cke_o,
  output logic [Memories-1:0]            sd_cs_n_o,
  output logic [Memories-1:0]            sd_ras_n_o,
  output logic [Memories-1:0]            sd_cas_n_o,
  output logic [Memories-1:0]            sd_we_n_o,
  output logic [Memories*BankBits-1:0]   sd_ba_o,
  output logic [Memories*RowBits-1:0]    sd_a_o,
  output logic [Memories*WordBits/8-1:0] sd_dqm_o,
  output logic [Memories*WordBits-1:0]   sd_dq_o,
  output logic [Memories-1:0]            sd_dq_oe_o,
  input  logic [Memories*WordBits-1:0]   sd_dq_i,

  output logic                           ready_o,
  output logic [Memories*32-1:0]         row_hits_o,
  output logic [Memories*32-1:0]         row_misses_o,
  output logic [Memories*32-1:0]         refreshes_o,
  output logic [Memories*32-1:0]         stall_cycles_o,
  output logic [Memories*32-1:0]         refresh_cycles_o,
  output logic [Memories*32-1:0]         cache_hits_o,
  output logic [1:0]                     organisation_o  // the Organisation parameter
);

  if (Organisation > 3 || DimBits < 5 || DimBits > 12 || TagBits < 1 ||
      AddrDepth < 2 || VoxelDepth < 2 || CacheWords == 1 ||
      (CacheWords & (CacheWords - 1)) != 0) begin : g_bad_params
    $error("dmvr_voxel_memory: needs Organisation 0..3, DimBits 5..12, TagBits >= 1, ",
           "FIFO depths >= 2, CacheWords 0 or a power of two >= 2");
  end

  localparam int unsigned CtrlReqBits = 1 + BankBits + RowBits + ColBits + 1 + WordBits;
  localparam int unsigned LocalBits   = DimBits;        // (base + 1) >> 1 < 2^DimBits
  localparam int unsigned LaneIdxBits = $clog2(Memories * WordBits / 32);  // a 32-bit lane
  // The block index (linear: word index) modulo 2^IndexBits: exact, since the layout fits.
  localparam int unsigned IndexBits   = RowBits + BankBits + ((Linear != 0) ? ColBits + 3 : 0);
  localparam int unsigned BlockShift  = (Linear != 0) ? 0 : 3;  // local coordinate to block
  localparam logic [1:0]  OrganisationId = 2'(Organisation);

  // ---- the request, behind a skid buffer ----
  logic                 head_valid, head_take;
  logic [ReqWidth-1:0]  head;
  logic [TagBits-1:0]   head_tag;
  logic [3*PhaseBits-1:0] head_phase;  // per axis base & (interleave - 1), x lowest
  logic                 wr_head_valid, wr_take;
  logic [WrWidth-1:0]   wr_head;

  dmvr_skid_buffer #(.Width(ReqWidth)) u_req (
    .clk_i, .rst_i,
    .in_valid_i(req_valid_i), .in_ready_o(req_ready_o), .in_data_i(req_data_i),
    .out_valid_o(head_valid), .out_ready_i(head_take), .out_data_o(head)
  );
  dmvr_skid_buffer #(.Width(WrWidth)) u_wr (
    .clk_i, .rst_i,
    .in_valid_i(wr_valid_i), .in_ready_o(wr_ready_o), .in_data_i(wr_data_i),
    .out_valid_o(wr_head_valid), .out_ready_i(wr_take), .out_data_o(wr_head)
  );

  assign head_tag = head[0 +: TagBits];
  // dimm4 has no phase in x: its word at x holds both x neighbours.
  always_comb begin
    for (int a = 0; a < 3; a++) begin
      head_phase[a * PhaseBits +: PhaseBits] = head[TagBits + a * DimBits +: PhaseBits];
    end
    if (Dimm != 0) head_phase[0] = 1'b0;  // PhaseBits is 1
  end

  // ---- per memory: its word's address, the address FIFO, the controller ----
  // Per memory its word {column, row, bank} in this pass, and whether it has one.
  localparam int unsigned LocBits  = ColBits + RowBits + BankBits;
  localparam int unsigned LaneBits = (Linear != 0) ? 24 : 3 * PhaseBits;  // kept with the tag
  logic [Memories*LocBits-1:0] pass_word;
  logic [Memories-1:0]         pass_has_word;
  logic [LaneBits-1:0]         head_lanes;  // linear: each neighbour's memory; else the phase
  logic [Memories-1:0] addr_ready, addr_room, order_ready, voxel_valid, voxel_take;
  logic [Memories*WordBits-1:0] voxel_word;  // bits 32·s: the voxel whose lane is s
  logic                 tag_ready, all_addr_ready;
  logic [MemoryBits-1:0] wr_memory;
  logic                 wr_exists;  // the organisation has memory wr_memory
  logic [Memories-1:0]  ctrl_up;
  logic                 tag_valid, tag_push, rsp_take, out_ready;
  logic                 issue;      // a pass of the head sample goes to the address FIFOs
  logic [1:0]           issue_pass, issue_last;  // linear: the pass, the sample's last one

  assign wr_memory      = wr_head[MemoryBits-1:0];
  assign all_addr_ready = &((addr_room & order_ready) | ~pass_has_word);
  // A write goes first; a read needs room in its memories' address FIFOs and, first pass, the
  // tag FIFO.
  assign wr_exists = (wr_memory >> $clog2(Memories)) == '0;
  assign wr_take   = wr_head_valid &&
                     (!wr_exists || addr_ready[wr_memory[$clog2(Memories)-1:0]]);
  assign issue     = head_valid && !wr_head_valid && all_addr_ready &&
                     (issue_pass != 2'd0 || tag_ready);
  assign tag_push  = issue && issue_pass == 2'd0;
  assign head_take = issue && issue_pass == issue_last;

  // ---- the word's address ----
  // With an interleave of n = 2^PhaseBits per axis (2; cubic64 4; dimm4's x 1), memory m at
  // position m_a holds a neighbour base + d iff d_a = (m_a - q_a) mod n is 0 or 1 on every axis
  // (q_a = base_a mod n), at local coordinate (base_a + d_a) / n = L_a + c_a, where L_a = base_a
  // / n and c_a = m_a < q_a (the neighbour wraps to the next local word). Its block is B_a +
  // k_a, B_a = L_a >> 3 and k_a = c_a when L_a ends in 7 (the carry crosses a block). The block
  // index is linear in the block coordinates, so its products are taken once, at B, for all the
  // memories; a memory's k adds the steps.
  //   linear map: i = bx + X·by + XY·bz (X, Y = cfg_blocks_x/y, XY = X·Y);
  //   xy map: i = (bx >> 1) + hx·(by >> 1) + hxy·bz (hx = (X + 1) >> 1, hy alike, hxy = hx·hy).
  logic [8:0]             head_low;    // L & 7 per axis, x lowest
  logic [3*BlockBits-1:0] head_block;  // B
  logic [2:0]             head_edge;   // L_a & 7 == 7
  logic [BlockBits-1:0]   half_x, half_y;
  logic                   bank_map;
  logic [IndexBits-1:0]   step_y, step_z, term_x, term_y, term_z;

  always_comb begin
    logic [LocalBits-1:0] l;
    for (int a = 0; a < 3; a++) begin
      l = head[TagBits + a * DimBits +: DimBits] >>
          ((Linear != 0 || (a == 0 && Dimm != 0)) ? 0 : PhaseBits);
      head_low[a * 3 +: 3] = l[2:0];
      // Linear: the coordinates themselves, so that the terms below sum to the word index.
      head_block[a * BlockBits +: BlockBits] = BlockBits'({1'b0, l} >> BlockShift);
      head_edge[a] = &l[2:0];
    end
  end
  assign half_x = BlockBits'(({1'b0, cfg_blocks_x_i} + 1'b1) >> 1);
  assign half_y = BlockBits'(({1'b0, cfg_blocks_y_i} + 1'b1) >> 1);
  // Three multipliers, their operands chosen by the bank map (linear has none).
  assign bank_map = cfg_bank_map_i && Linear == 0;
  always_comb begin
    logic [IndexBits-1:0] ax, ay, by;
    ax     = bank_map ? IndexBits'(half_x) : IndexBits'(cfg_blocks_x_i);
    ay     = bank_map ? IndexBits'(half_y) : IndexBits'(cfg_blocks_y_i);
    by     = IndexBits'(head_block[BlockBits +: BlockBits]) >> bank_map;
    step_y = ax;
    step_z = ax * ay;
    term_x = IndexBits'(head_block[0 +: BlockBits]) >> bank_map;
    term_y = ax * by;
    term_z = step_z * IndexBits'(head_block[2 * BlockBits +: BlockBits]);
  end

  // A memory's word {column, row, bank}, LSB first, from its carries c and the shared terms
  // above (sy, sz the steps, tx, ty, tz the terms).
  function automatic logic [ColBits+RowBits+BankBits-1:0] locate(
      input logic [2:0] carry, input logic xy,
      input logic [8:0] low, input logic [3*BlockBits-1:0] block,
      input logic [2:0] edge_of, input logic [IndexBits-1:0] sy, sz, tx, ty, tz);
    logic [2:0]           crossed, column_x, column_y, column_z;
    logic [1:0]           odd;
    logic                 add_x;
    logic [IndexBits-1:0] index;
    crossed  = carry & edge_of;
    column_x = low[0 +: 3] + 3'(carry[0]);  // the low bits of L + c
    column_y = low[3 +: 3] + 3'(carry[1]);
    column_z = low[6 +: 3] + 3'(carry[2]);
    // The xy map halves bx and by: a crossing adds to the half only from an odd block.
    odd   = {block[BlockBits], block[0]} | {2{~xy}};
    add_x = crossed[0] & odd[0];
    index = tx + IndexBits'(add_x) + ty + ((crossed[1] & odd[1]) ? sy : '0) + tz +
            (crossed[2] ? sz : '0);
    if (!xy) begin
      locate = {column_z, column_y, column_x, RowBits'(index >> BankBits), index[BankBits-1:0]};
    end else begin
      locate = {column_z, column_y, column_x, RowBits'(index), block[BlockBits] ^ crossed[1],
                block[0] ^ crossed[0]};
    end
  endfunction

  // Per axis of memory position p and base phase q, x lowest: whether the memory holds a
  // neighbour, (p - q) mod n being 0 or 1, and whether that neighbour wraps to the next local
  // word, p < q.
  function automatic logic [2:0] holds_of(input logic [3*PhaseBits-1:0] p, q);
    logic [PhaseBits-1:0] d;
    for (int a = 0; a < 3; a++) begin
      d           = p[a * PhaseBits +: PhaseBits] - q[a * PhaseBits +: PhaseBits];
      holds_of[a] = PhaseBits == 1 || !d[PhaseBits-1];
    end
  endfunction
  function automatic logic [2:0] carry_of(input logic [3*PhaseBits-1:0] p, q);
    for (int a = 0; a < 3; a++) begin
      carry_of[a] = p[a * PhaseBits +: PhaseBits] < q[a * PhaseBits +: PhaseBits];
    end
  endfunction

  // Linear: how many of the neighbours before d (in d order) have d's memory, per d; each pair
  // {k, k + 1} of the offsets k = 0, X, XY, X + XY adds at most one to a memory, so 0..3.
  function automatic logic [15:0] ranks_of(input logic [23:0] memory_of);
    logic [1:0] r;
    for (int d = 0; d < 8; d++) begin
      r = 2'd0;
      for (int e = 0; e < 8; e++) begin
        if (e < d && memory_of[3 * e +: 3] == memory_of[3 * d +: 3]) r = r + 2'd1;
      end
      ranks_of[2 * d +: 2] = r;
    end
  endfunction
  function automatic logic [1:0] last_of(input logic [15:0] rank);
    last_of = 2'd0;
    for (int d = 0; d < 8; d++) begin
      if (rank[2 * d +: 2] > last_of) last_of = rank[2 * d +: 2];
    end
  endfunction

  if (Linear != 0) begin : g_linear
    // Neighbour d's word index i + dx + dy·X + dz·XY, i the terms' sum; memory m takes in pass
    // p its neighbour of rank p.
    localparam logic [IndexBits-1:0] One = 1;
    logic [8*IndexBits-1:0] index;
    logic [23:0]            memory_of;
    logic [15:0]            rank;

    always_comb begin
      logic [IndexBits-1:0] i;
      for (int d = 0; d < 8; d++) begin
        i = term_x + term_y + term_z + (((d & 1) != 0) ? One : '0) +
            (((d & 2) != 0) ? step_y : '0) + (((d & 4) != 0) ? step_z : '0);
        index[d * IndexBits +: IndexBits] = i;
        memory_of[3 * d +: 3] = i[2:0];
      end
    end
    assign rank       = ranks_of(memory_of);
    assign issue_last = last_of(rank);
    assign head_lanes = memory_of;

    always_comb begin
      logic [IndexBits-4:0] j;  // the word within its memory
      j             = '0;
      pass_word     = '0;
      pass_has_word = '0;
      for (int m = 0; m < 8; m++) begin
        for (int d = 0; d < 8; d++) begin
          if (memory_of[3 * d +: 3] == 3'(m) && rank[2 * d +: 2] == issue_pass) begin
            j = index[d * IndexBits + 3 +: IndexBits - 3];
            pass_has_word[m] = 1'b1;
            pass_word[m * LocBits +: LocBits] = {j[ColBits-1:0],
                                                 j[ColBits + BankBits +: RowBits],
                                                 j[ColBits +: BankBits]};
          end
        end
      end
    end

    always_ff @(posedge clk_i) begin
      if (rst_i) issue_pass <= 2'd0;
      else if (issue) issue_pass <= head_take ? 2'd0 : issue_pass + 2'd1;
    end

    logic unused_linear;
    assign unused_linear = ^{head_low, head_edge, head_phase, half_x, half_y};
  end else begin : g_cubic
    for (genvar m = 0; m < Memories; m++) begin : g_word
      // The memory's position per axis, x lowest (dimm4's x: 0, both x in one word).
      localparam logic [3*PhaseBits-1:0] Position = (m << Dimm);
      assign pass_has_word[m] = &holds_of(Position, head_phase);
      assign pass_word[m * LocBits +: LocBits] =
          locate(carry_of(Position, head_phase), bank_map, head_low, head_block, head_edge,
                 step_y, step_z, term_x, term_y, term_z);
    end
    assign issue_pass = 2'd0;
    assign issue_last = 2'd0;
    assign head_lanes = head_phase;
  end

  for (genvar m = 0; m < Memories; m++) begin : g_memory
    localparam logic [MemoryBits-1:0] Index = m;
    logic [LocBits-1:0]   word;
    logic [CtrlReqBits-1:0] read_req, write_req, fifo_in;
    logic                 push, fifo_valid, ctrl_ready;
    logic [CtrlReqBits-1:0] fifo_out;
    logic [LevelBits-1:0] level;
    logic [WordBits:0]    rsp;  // word, the controller's tag (unused)
    logic                 unused_tag;
    logic                 lookup, hit;  // a read of this pass; found in the word cache
    logic                 ctrl_valid, ctrl_take;
    logic [WordBits-1:0]  ctrl_word;

    assign word   = pass_word[m * LocBits +: LocBits];
    assign lookup = issue && pass_has_word[m];

    // Controller request LSB first: write, bank, row, column, tag (unused), wdata.
    assign read_req  = {{WordBits{1'b0}}, 1'b0, word, 1'b0};
    assign write_req = {wr_head[MemoryBits + BankBits + RowBits + ColBits +: WordBits], 1'b0,
                        wr_head[MemoryBits + BankBits + RowBits +: ColBits],
                        wr_head[MemoryBits + BankBits +: RowBits],
                        wr_head[MemoryBits +: BankBits], 1'b1};
    assign push      = (wr_take && wr_memory == Index) || (lookup && !hit);
    assign fifo_in   = wr_take ? write_req : read_req;

    dmvr_fifo_sync #(.Width(CtrlReqBits), .Depth(AddrDepth)) u_addr (
      .clk_i, .rst_i,
      .in_valid_i(push), .in_ready_o(addr_ready[m]), .in_data_i(fifo_in),
      .out_valid_o(fifo_valid), .out_ready_i(ctrl_ready), .out_data_o(fifo_out),
      .level_o(level)
    );
    // Counting the word leaving this cycle, so that a limit of 1 still takes one per cycle.
    assign addr_room[m] = addr_ready[m] &&
                          (level - LevelBits'(fifo_valid && ctrl_ready) < cfg_addr_limit_i);

    dmvr_sdram_ctrl #(
      .BankBits(BankBits), .RowBits(RowBits), .ColBits(ColBits), .DataBits(WordBits),
      .TagBits(1), .RspDepth(VoxelDepth)
    ) u_ctrl (
      .clk_i, .rst_i,
      .cfg_cas_latency_i, .cfg_t_rcd_i, .cfg_t_rp_i, .cfg_t_ras_i, .cfg_t_rc_i, .cfg_t_rrd_i,
      .cfg_t_wr_i, .cfg_t_rfc_i, .cfg_t_mrd_i, .cfg_t_refi_i, .cfg_t_init_i,
      .req_valid_i(fifo_valid), .req_ready_o(ctrl_ready), .req_data_i(fifo_out),
      .rsp_valid_o(ctrl_valid), .rsp_ready_i(ctrl_take), .rsp_data_o(rsp),
      .sd_cke_o(sd_cke_o[m]), .sd_cs_n_o(sd_cs_n_o[m]), .sd_ras_n_o(sd_ras_n_o[m]),
      .sd_cas_n_o(sd_cas_n_o[m]), .sd_we_n_o(sd_we_n_o[m]),
      .sd_ba_o(sd_ba_o[m * BankBits +: BankBits]), .sd_a_o(sd_a_o[m * RowBits +: RowBits]),
      .sd_dqm_o(sd_dqm_o[m * WordBits / 8 +: WordBits / 8]),
      .sd_dq_o(sd_dq_o[m * WordBits +: WordBits]),
      .sd_dq_oe_o(sd_dq_oe_o[m]), .sd_dq_i(sd_dq_i[m * WordBits +: WordBits]),
      .ready_o(ctrl_up[m]),
      .row_hits_o(row_hits_o[m * 32 +: 32]), .row_misses_o(row_misses_o[m * 32 +: 32]),
      .refreshes_o(refreshes_o[m * 32 +: 32]), .stall_cycles_o(stall_cycles_o[m * 32 +: 32]),
      .refresh_cycles_o(refresh_cycles_o[m * 32 +: 32])
    );
    assign ctrl_word  = rsp[WordBits:1];
    assign unused_tag = rsp[0];

    if (CacheWords != 0) begin : g_cache
      // The word cache: fully associative, the oldest word replaced, emptied by a host write.
      // Tags change at the lookup and words at the response, both in request order, so a hit's
      // word is in its slot by the time the hit reaches the response (every fill before it
      // taken). The order FIFO says, per read, where its word comes from.
      localparam int unsigned SlotBits = $clog2(CacheWords);
      logic [CacheWords-1:0]          line_valid;
      logic [CacheWords*LocBits-1:0]  line_tag;
      logic [CacheWords*WordBits-1:0] line_word;
      logic [WordBits-1:0]            cached_word;  // the word in slot order_slot
      logic [SlotBits-1:0]            hit_slot, oldest, order_slot;
      logic                           allocate, order_valid, order_hit, order_fill;
      logic [$clog2(TagDepth + 1)-1:0] unused_order_level;
      logic [31:0]                    hits;

      always_comb begin
        hit      = 1'b0;
        hit_slot = '0;
        for (int k = 0; k < CacheWords; k++) begin
          if (cfg_cache_i && line_valid[k] && line_tag[k * LocBits +: LocBits] == word) begin
            hit      = 1'b1;
            hit_slot = SlotBits'(k);
          end
        end
      end
      assign allocate = lookup && !hit && cfg_cache_i;

      dmvr_fifo_sync #(.Width(SlotBits + 2), .Depth(TagDepth)) u_order (
        .clk_i, .rst_i,
        .in_valid_i(lookup), .in_ready_o(order_ready[m]),
        .in_data_i({hit ? hit_slot : oldest, hit, allocate}),
        .out_valid_o(order_valid), .out_ready_i(voxel_take[m]),
        .out_data_o({order_slot, order_hit, order_fill}), .level_o(unused_order_level)
      );

      // Slots by a loop of constant slices: Yosys 0.23 builds a variable part-select
      // (slot * width) as a shifter over the whole array, several thousand LUTs here.
      always_ff @(posedge clk_i) begin
        for (int k = 0; k < CacheWords; k++) begin
          if (rst_i || wr_take) line_valid[k] <= 1'b0;
          else if (allocate && oldest == SlotBits'(k)) line_valid[k] <= 1'b1;
          if (allocate && oldest == SlotBits'(k)) line_tag[k * LocBits +: LocBits] <= word;
          if (voxel_take[m] && order_fill && order_slot == SlotBits'(k)) begin
            line_word[k * WordBits +: WordBits] <= ctrl_word;
          end
        end
        if (rst_i) oldest <= '0;
        else if (allocate) oldest <= oldest + 1'b1;
        if (rst_i) hits <= '0;
        else if (lookup && hit) hits <= hits + 32'd1;
      end

      always_comb begin
        cached_word = line_word[0 +: WordBits];
        for (int k = 1; k < CacheWords; k++) begin
          if (order_slot == SlotBits'(k)) cached_word = line_word[k * WordBits +: WordBits];
        end
      end
      assign voxel_valid[m] = order_valid && (order_hit || ctrl_valid);
      assign voxel_word[m * WordBits +: WordBits] = order_hit ? cached_word : ctrl_word;
      assign ctrl_take = voxel_take[m] && !order_hit;
      assign cache_hits_o[m * 32 +: 32] = hits;
    end else begin : g_no_cache
      assign hit            = 1'b0;
      assign order_ready[m] = 1'b1;
      assign voxel_valid[m] = ctrl_valid;
      assign voxel_word[m * WordBits +: WordBits] = ctrl_word;
      assign ctrl_take      = voxel_take[m];
      assign cache_hits_o[m * 32 +: 32] = '0;
    end
  end
  if (CacheWords == 0) begin : g_no_caches
    logic unused_cache;
    assign unused_cache = cfg_cache_i;
  end

  // ---- responses: the tag and lanes in request order, the eight voxels permuted ----
  // Each pass takes one word from every memory it needs (cubic8 and dimm4: one pass, all;
  // cubic64: one pass, eight).
  logic [TagBits+LaneBits-1:0] tag_out;
  logic [$clog2(TagDepth + 1)-1:0] unused_tag_level;
  logic [RspWidth-1:0]    response;
  logic [8*LaneIdxBits-1:0] out_lane; // per d, the 32-bit lane of voxel_word holding it
  logic [8*32-1:0]        lane_voxel; // per d, that lane's voxel
  logic [15:0]            out_rank;   // per d, the pass that brings it
  logic [1:0]             collect_pass, out_last;
  logic [Memories-1:0]    need;       // the memories this pass takes a word from
  logic [8*32-1:0]        collected;  // linear: the voxels of the passes before
  logic                   pass_ready, out_final, pass_take;

  dmvr_fifo_sync #(.Width(TagBits + LaneBits), .Depth(TagDepth)) u_tag (
    .clk_i, .rst_i,
    .in_valid_i(tag_push), .in_ready_o(tag_ready), .in_data_i({head_lanes, head_tag}),
    .out_valid_o(tag_valid), .out_ready_i(rsp_take), .out_data_o(tag_out),
    .level_o(unused_tag_level)
  );

  if (Linear != 0) begin : g_collect
    assign out_lane = tag_out[TagBits +: 24];
    assign out_rank = ranks_of(out_lane);
    assign out_last = last_of(out_rank);
    always_comb begin
      need = '0;
      for (int d = 0; d < 8; d++) begin
        if (out_rank[2 * d +: 2] == collect_pass) need[out_lane[3 * d +: 3]] = 1'b1;
      end
    end
    always_ff @(posedge clk_i) begin
      if (rst_i) collect_pass <= 2'd0;
      else if (pass_take) collect_pass <= out_final ? 2'd0 : collect_pass + 2'd1;
      for (int d = 0; d < 8; d++) begin
        if (pass_take && out_rank[2 * d +: 2] == collect_pass) begin
          collected[32 * d +: 32] <= lane_voxel[32 * d +: 32];
        end
      end
    end
  end else begin : g_permute
    // Neighbour d is at position (q_a + d_a) mod n per axis: in cubic8 and cubic64 the memory,
    // in dimm4 (x: d_x) the lane.
    always_comb begin
      logic [PhaseBits-1:0] q, step;
      for (int d = 0; d < 8; d++) begin
        for (int a = 0; a < 3; a++) begin
          q       = tag_out[TagBits + a * PhaseBits +: PhaseBits];
          step    = '0;
          step[0] = ((d >> a) & 1) != 0;
          out_lane[d * LaneIdxBits + a * PhaseBits +: PhaseBits] = q + step;
        end
      end
    end
    // The memories that hold a word of the sample: every one but in cubic64.
    for (genvar m = 0; m < Memories; m++) begin : g_need
      localparam logic [3*PhaseBits-1:0] Position = (m << Dimm);
      assign need[m] = &holds_of(Position, tag_out[TagBits +: 3 * PhaseBits]);
    end
    assign out_rank     = '0;
    assign out_last     = 2'd0;
    assign collect_pass = 2'd0;
    assign collected    = '0;
  end

  // An AND-OR tree of constant slices (a variable part-select is a shifter in Yosys 0.23).
  always_comb begin
    lane_voxel = '0;
    for (int d = 0; d < 8; d++) begin
      for (int l = 0; l < Memories * WordBits / 32; l++) begin
        if (out_lane[d * LaneIdxBits +: LaneIdxBits] == LaneIdxBits'(l)) begin
          lane_voxel[32 * d +: 32] = lane_voxel[32 * d +: 32] | voxel_word[32 * l +: 32];
        end
      end
    end
  end

  assign pass_ready = tag_valid && &(voxel_valid | ~need);
  assign out_final  = collect_pass == out_last;
  assign pass_take  = pass_ready && (!out_final || out_ready);
  assign rsp_take   = pass_ready && out_final && out_ready;
  assign voxel_take = need & {Memories{pass_take}};

  always_comb begin
    response = '0;
    response[0 +: TagBits] = tag_out[0 +: TagBits];
    for (int d = 0; d < 8; d++) begin
      response[TagBits + d * 32 +: 32] =
          out_rank[2 * d +: 2] == collect_pass ? lane_voxel[32 * d +: 32]
                                               : collected[32 * d +: 32];
    end
  end

  dmvr_skid_buffer #(.Width(RspWidth)) u_rsp (
    .clk_i, .rst_i,
    .in_valid_i(rsp_take), .in_ready_o(out_ready), .in_data_i(response),
    .out_valid_o(rsp_valid_o), .out_ready_i(rsp_ready_i), .out_data_o(rsp_data_o)
  );

  assign ready_o        = &ctrl_up;
  assign organisation_o = OrganisationId;

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            req_valid_i && !req_ready_o |=> req_valid_i && $stable(req_data_i));
  WrHold: assert property (@(posedge clk_i) disable iff (rst_i)
            wr_valid_i && !wr_ready_o |=> wr_valid_i && $stable(wr_data_i));
  WrMemory: assert property (@(posedge clk_i) disable iff (rst_i)
              wr_valid_i |-> (wr_data_i[MemoryBits-1:0] >> $clog2(Memories)) == '0);
  AddrLimit: assert property (@(posedge clk_i) disable iff (rst_i)
               cfg_addr_limit_i != '0 && cfg_addr_limit_i <= LevelBits'(AddrDepth));
  // A memory's word never arrives before its sample's tag (same reads, in order).
  Aligned: assert property (@(posedge clk_i) disable iff (rst_i)
             !tag_valid |-> voxel_valid == '0);
`endif

endmodule

`default_nettype wire
