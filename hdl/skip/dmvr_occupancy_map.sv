// dmvr_occupancy_map: the frame's occupancy map of space leaping, one bit per sub-cube, built
// from the sub-cubes' density ranges and the current classification (chapter 7).
//   Latency   : busy_o is high for 2^(bx + by + bz) + 3 cycles after build_i (every packed
//               entry of the grid) and, in table mode, 2^D + 2 more (NEXT); map_empty_o is the
//               bit of map_addr_i one cycle before
//   Interfaces: frame registers (subcube_log2_i, vol_dim_i, class_mode_i, zero_i, intervals);
//               tf_* the transfer function's writes (opacity != 0 per entry); build_i/busy_o;
//               rng_* dmvr_subcube_ranges' read port; map_* the map's read port;
//               empty_o the build's count of empty sub-cubes
//   Model     : cpp_model/include/dmvr/fixed/space_leap.h  dmvr::occupancy_map()  (bit-exact)
//   Test      : tests/unit/skip/test_dmvr_occupancy_map.cpp
// Purpose: docs/interfaces.md §11. Table mode: a sub-cube [lo, hi] is occupied iff some TF[j],
//   lo <= j <= hi, has opacity != 0; the build first tabulates, for each j, the first such
//   entry at or above j (NEXT[j], 2^D for none) in one pass from the top, then tests
//   NEXT[lo] <= hi for each sub-cube. Interval mode: iff some interval i < interval_count_i has
//   LO_i <= hi·2^W and HI_i >= lo·2^W. zero_i: also occupied iff hi != 0.
// Ports:
//   subcube_log2_i, vol_dim_i: as dmvr_subcube_ranges (the same grid and entries); registered,
//   constant during a build and while the map is read.
//   class_mode_i (1: intervals), interval_count_i [4] (1..8), interval_lo_i, interval_hi_i
//   [8 × (D+W+1)] (interval 0 at the LSB), zero_i: sampled throughout the build.
//   tf_we_i, tf_addr_i [D], tf_opaque_i: the classification table's writes (between frames),
//   tf_opaque_i = the entry's opacity != 0. Like the table, the bits are undefined after a reset
//   until written: a table-mode build needs the whole table written first.
//   build_i: a pulse starts a build (ignored while busy_o). rng_addr_o, rng_data_i [2D] (lo in
//   the low bits): the ranges, read with one cycle of latency.
//   map_addr_i [MapAddrBits], map_empty_o: the last build's bit (1 = empty) of an entry,
//   registered. Entries of the packed space outside the grid are empty and not counted.
//   empty_o: the empty sub-cubes of the grid, counted by the last build.
`default_nettype none

module dmvr_occupancy_map #(
  parameter  int unsigned MapAddrBits = 12,
  parameter  bit          BlockRam    = 1'b1,  // as dmvr_subcube_ranges
  localparam int unsigned NB          = dmvr_fixed_pkg::DIM_BITS,
  localparam int unsigned D           = dmvr_fixed_pkg::DENSITY_BITS,
  localparam int unsigned W           = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned LW          = dmvr_skip_pkg::LW,
  localparam int unsigned SNB         = dmvr_skip_pkg::NB,  // its functions' widths
  localparam int unsigned IW          = D + W + 1
) (
  input  logic                   clk_i,
  input  logic                   rst_i,

  input  logic [LW-1:0]          subcube_log2_i,
  input  logic [3*(NB+1)-1:0]    vol_dim_i,
  input  logic                   class_mode_i,
  input  logic [3:0]             interval_count_i,
  input  logic [8*IW-1:0]        interval_lo_i,
  input  logic [8*IW-1:0]        interval_hi_i,
  input  logic                   zero_i,

  input  logic                   tf_we_i,
  input  logic [D-1:0]           tf_addr_i,
  input  logic                   tf_opaque_i,

  input  logic                   build_i,
  output logic                   busy_o,

  output logic [MapAddrBits-1:0] rng_addr_o,
  input  logic [2*D-1:0]         rng_data_i,

  input  logic [MapAddrBits-1:0] map_addr_i,
  output logic                   map_empty_o,
  output logic [MapAddrBits:0]   empty_o
);

  // ---- the grid ----
  logic [LW-1:0] bits_q [3];
  logic [NB-1:0] last_q [3];  // the largest sub-cube coordinate per axis
  logic [LW+1:0] total_bits;
  always_ff @(posedge clk_i) begin
    for (int a = 0; a < 3; a++) begin
      bits_q[a] <= dmvr_skip_pkg::field_bits(
          (SNB + 1)'(vol_dim_i[a * (NB + 1) +: NB + 1]), subcube_log2_i);
      last_q[a] <= NB'((vol_dim_i[a * (NB + 1) +: NB + 1] - (NB + 1)'(1)) >> subcube_log2_i);
    end
  end
  assign total_bits = (LW + 2)'(bits_q[0]) + (LW + 2)'(bits_q[1]) + (LW + 2)'(bits_q[2]);

  // ---- opacity != 0 per table entry, and NEXT ----
  logic opaque [2**D];
  logic opaque_q;
  logic [D:0] next [2**D];
  logic [D:0] next_q;

  // ---- the build: NEXT from the top (table mode), then every packed entry ----
  typedef enum logic [1:0] {IDLE, NEXT_PASS, MAP_PASS} phase_e;
  phase_e phase_q;
  logic [D:0]             j_q;           // NEXT pass: the entry read (2^D - 1 down to 0)
  logic                   j_valid_q;     // opaque_q is entry j_w_q's bit
  logic [D-1:0]           j_w_q;
  logic [D:0]             running_q;     // NEXT of the entry above
  logic [MapAddrBits:0]   e_q;           // MAP pass: the entry whose range is read
  logic [MapAddrBits:0]   e_end;
  logic                   s1_q, s2_q;    // the pipeline: range arrives, NEXT[lo] arrives
  logic [MapAddrBits-1:0] s1_addr_q, s2_addr_q;
  logic                   s1_inside_q, s2_inside_q;
  logic [D-1:0]           s2_hi_q;
  logic                   s2_occupied_q;  // by the intervals or zero_i (table mode: NEXT too)
  logic [MapAddrBits:0]   empty_q;

  assign e_end = (MapAddrBits + 1)'(1) << total_bits;

  // Whether entry e lies inside the grid (each coordinate at most the axis's last).
  function automatic logic in_grid(input logic [MapAddrBits:0] e, input logic [LW-1:0] bx,
                                   input logic [LW-1:0] by, input logic [LW-1:0] bz,
                                   input logic [NB-1:0] lx, input logic [NB-1:0] ly,
                                   input logic [NB-1:0] lz);
    logic [3*NB-1:0] rest, cx, cy, cz;
    rest = (3 * NB)'(e);
    cx = rest & ~({3 * NB{1'b1}} << bx);
    rest = rest >> bx;
    cy = rest & ~({3 * NB{1'b1}} << by);
    rest = rest >> by;
    cz = rest & ~({3 * NB{1'b1}} << bz);
    in_grid = cx <= (3 * NB)'(lx) && cy <= (3 * NB)'(ly) && cz <= (3 * NB)'(lz);
  endfunction

  // Occupied by the intervals or by zero_i, from a range.
  logic [D-1:0] s1_lo, s1_hi;
  logic         s1_occupied;
  assign s1_lo = rng_data_i[0 +: D];
  assign s1_hi = rng_data_i[D +: D];
  always_comb begin
    s1_occupied = zero_i && s1_hi != '0;
    for (int unsigned i = 0; i < 8; i++) begin
      if (class_mode_i && 4'(i) < interval_count_i &&
          IW'({s1_lo, {W{1'b0}}}) <= interval_hi_i[i * IW +: IW] &&
          IW'({s1_hi, {W{1'b0}}}) >= interval_lo_i[i * IW +: IW]) begin
        s1_occupied = 1'b1;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      phase_q   <= IDLE;
      j_valid_q <= 1'b0;
      s1_q      <= 1'b0;
      s2_q      <= 1'b0;
      empty_q   <= '0;
    end else begin
      j_valid_q <= 1'b0;
      s1_q      <= phase_q == MAP_PASS && e_q != e_end;
      s2_q      <= s1_q;
      unique case (phase_q)
        IDLE: begin
          if (build_i) begin
            empty_q <= '0;
            if (class_mode_i) begin
              phase_q <= MAP_PASS;
            end else begin
              phase_q   <= NEXT_PASS;
              j_q       <= (D + 1)'(2**D - 1);
              running_q <= (D + 1)'(2**D);
            end
            e_q <= '0;
          end
        end
        NEXT_PASS: begin
          if (!j_q[D]) begin  // entries 2^D - 1 .. 0 are read; j_q wraps below 0
            j_q       <= j_q - (D + 1)'(1);
            j_valid_q <= 1'b1;
            j_w_q     <= j_q[D-1:0];
          end else if (!j_valid_q) begin
            phase_q <= MAP_PASS;
          end
        end
        MAP_PASS: begin
          if (e_q != e_end) e_q <= e_q + (MapAddrBits + 1)'(1);
          else if (!s1_q && !s2_q) phase_q <= IDLE;
        end
        default: phase_q <= IDLE;
      endcase
      if (j_valid_q && opaque_q) running_q <= {1'b0, j_w_q};
      if (s2_q && s2_inside_q && !(s2_occupied_q || (!class_mode_i && next_q <= {1'b0, s2_hi_q})))
        empty_q <= empty_q + (MapAddrBits + 1)'(1);
    end
    s1_addr_q     <= e_q[MapAddrBits-1:0];
    s1_inside_q   <= in_grid(e_q, bits_q[0], bits_q[1], bits_q[2], last_q[0], last_q[1],
                            last_q[2]);
    s2_addr_q     <= s1_addr_q;
    s2_inside_q   <= s1_inside_q;
    s2_hi_q       <= s1_hi;
    s2_occupied_q <= s1_occupied;
  end
  assign busy_o     = phase_q != IDLE;
  assign rng_addr_o = e_q[MapAddrBits-1:0];
  assign empty_o    = empty_q;

  // NEXT[j] as the pass writes it: j when entry j is opaque, else NEXT[j + 1].
  logic [D:0] next_w;
  assign next_w = opaque_q ? {1'b0, j_w_q} : running_q;
  logic map_we, map_w;
  assign map_we = s2_q;
  assign map_w  = !s2_inside_q ||
                  !(s2_occupied_q || (!class_mode_i && next_q <= {1'b0, s2_hi_q}));

  always_ff @(posedge clk_i) begin
    if (tf_we_i) opaque[tf_addr_i] <= tf_opaque_i;
    opaque_q <= opaque[j_q[D-1:0]];
    if (j_valid_q) next[j_w_q] <= next_w;
    next_q <= next[s1_lo];
  end

  if (BlockRam) begin : g_block
    (* ram_style = "block" *)
    logic map [2**MapAddrBits];
    always_ff @(posedge clk_i) begin
      if (map_we) map[s2_addr_q] <= map_w;
      map_empty_o <= map[map_addr_i];
    end
  end else begin : g_distributed
    (* ram_style = "distributed" *)
    logic map [2**MapAddrBits];
    always_ff @(posedge clk_i) begin
      if (map_we) map[s2_addr_q] <= map_w;
      map_empty_o <= map[map_addr_i];
    end
  end

`ifndef SYNTHESIS
  TableBetweenBuilds: assert property (@(posedge clk_i) disable iff (rst_i)
             tf_we_i |-> !busy_o);
  IntervalCount: assert property (@(posedge clk_i) disable iff (rst_i)
             busy_o && class_mode_i |-> interval_count_i >= 4'd1 && interval_count_i <= 4'd8);
`endif

endmodule

`default_nettype wire
