// dmvr_subcube_ranges: per sub-cube the smallest and largest density of the voxels its samples
// read, gathered from the volume as it is downloaded (space leaping, chapter 7).
//   Latency   : a voxel updates the one to eight sub-cubes that read it, one per cycle
//               (vox_ready_o stays low until its last update issues); a clear takes
//               2^MapAddrBits cycles; rd_data_o is the entry at rd_addr_i one cycle before
//   Interfaces: frame registers subcube_log2_i, vol_dim_i; clear_i/busy_o; vox_* the
//               downloaded voxels (valid/ready); tab_* direct entry writes; rd_* read port
//   Model     : cpp_model/include/dmvr/fixed/space_leap.h  dmvr::subcube_ranges()  (bit-exact)
//   Test      : tests/unit/skip/test_dmvr_subcube_ranges.cpp
// Purpose: docs/interfaces.md §11. Sub-cube c of size 2^L holds the samples whose base voxel
//   lies in [c·2^L, c·2^L + 2^L - 1] per axis; they read voxels up to c·2^L + 2^L, so a voxel v
//   belongs to sub-cube v >> L and, on each axis where v is a sub-cube's first voxel and not 0,
//   also to the one below. Entry layout: lo [D] in the low bits, hi [D] above; an entry is
//   dmvr_skip_pkg::entry(c) (coordinates packed, each field as wide as the axis needs).
// Ports:
//   subcube_log2_i [LW]: L, 1..DIM_BITS. vol_dim_i [3 × (DIM_BITS+1)]: n_x, n_y, n_z. Both
//   registered here (a change applies from the next cycle) and constant while voxels stream.
//   fits_o: the grid's packed entries fit 2^MapAddrBits (else updates wrap: the RPU refuses to
//   leap).
//   clear_i: a pulse sets every entry to lo = 2^D - 1, hi = 0 (busy_o meanwhile; an update in
//   progress is dropped).
//   vox_data_i, LSB first: x, y, z [DIM_BITS each], density [D]. Each voxel of the volume once
//   after a clear; the ranges are then those of the model (a voxel written twice keeps both
//   values in its ranges).
//   tab_we_i, tab_addr_i, tab_data_i: writes an entry (lo, hi) directly (the host's back door),
//   only while nothing else runs (asserted).
//   rd_addr_i, rd_data_o: the entry, registered; meaningful while no voxel updates (the map
//   build reads it between downloads).
`default_nettype none

module dmvr_subcube_ranges #(
  parameter  int unsigned MapAddrBits = 12,    // entries: 2^MapAddrBits sub-cubes at most
  // Block RAM (synthesis) or distributed RAM (netlist simulation: Yosys 0.23 has no
  // simulation model of RAMB18E1).
  parameter  bit          BlockRam    = 1'b1,
  localparam int unsigned NB          = dmvr_fixed_pkg::DIM_BITS,
  localparam int unsigned D           = dmvr_fixed_pkg::DENSITY_BITS,
  localparam int unsigned LW          = dmvr_skip_pkg::LW,
  localparam int unsigned SNB         = dmvr_skip_pkg::NB,  // its functions' widths
  localparam int unsigned VoxWidth    = 3 * NB + D
) (
  input  logic                   clk_i,
  input  logic                   rst_i,

  input  logic [LW-1:0]          subcube_log2_i,
  input  logic [3*(NB+1)-1:0]    vol_dim_i,
  output logic                   fits_o,

  input  logic                   clear_i,
  output logic                   busy_o,

  input  logic                   vox_valid_i,
  output logic                   vox_ready_o,
  input  logic [VoxWidth-1:0]    vox_data_i,

  input  logic                   tab_we_i,
  input  logic [MapAddrBits-1:0] tab_addr_i,
  input  logic [2*D-1:0]         tab_data_i,

  input  logic [MapAddrBits-1:0] rd_addr_i,
  output logic [2*D-1:0]         rd_data_o
);

  if (MapAddrBits < 1 || MapAddrBits > 3 * NB) begin : g_bad_params
    $error("dmvr_subcube_ranges: MapAddrBits must be 1..3·DIM_BITS");
  end

  // ---- the grid: L and each axis's field width ----
  logic [LW-1:0] l_q;
  logic [LW-1:0] bits_q [3];
  logic          fits_q;
  always_ff @(posedge clk_i) begin
    l_q <= subcube_log2_i;
    for (int a = 0; a < 3; a++) begin
      bits_q[a] <= dmvr_skip_pkg::field_bits(
          (SNB + 1)'(vol_dim_i[a * (NB + 1) +: NB + 1]), subcube_log2_i);
    end
    fits_q <= 32'(bits_q[0]) + 32'(bits_q[1]) + 32'(bits_q[2]) <= MapAddrBits;
  end
  assign fits_o = fits_q;

  // ---- the voxel being applied: its own sub-cube, the axes where it borders the one below,
  // and the corner (a subset of those axes) whose update issues this cycle ----
  logic          clearing_q, have_q, ready_q;
  logic [MapAddrBits-1:0] clear_addr_q;
  logic [NB-1:0] own_q [3];
  logic [2:0]    border_q, corner_q;
  logic [D-1:0]  dens_q;
  logic          take, last_update, have_d;
  logic [2:0]    corner_d;
  logic [2:0]    border_in;
  logic [NB-1:0] mask;

  assign mask = ~({NB{1'b1}} << l_q);
  for (genvar a = 0; a < 3; a++) begin : g_border
    logic [NB-1:0] v;
    assign v = vox_data_i[a * NB +: NB];
    assign border_in[a] = (v & mask) == '0 && v != '0;
  end
  // Corners walk the subsets of border_q downwards: border_q, ..., 0 (the own sub-cube last).
  assign last_update = corner_q == 3'b000;
  assign take        = vox_valid_i && ready_q;
  always_comb begin
    have_d   = have_q;
    corner_d = corner_q;
    if (have_q) begin
      corner_d = (corner_q - 3'd1) & border_q;
      if (last_update) have_d = 1'b0;
    end
    if (take) begin
      have_d   = 1'b1;
      corner_d = border_in;
    end
    if (clear_i) have_d = 1'b0;
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      clearing_q <= 1'b0;
      have_q     <= 1'b0;
      ready_q    <= 1'b0;
    end else begin
      have_q <= have_d;
      if (clear_i) begin
        clearing_q   <= 1'b1;
        clear_addr_q <= '0;
      end else if (clearing_q) begin
        clear_addr_q <= clear_addr_q + MapAddrBits'(1);
        if (clear_addr_q == {MapAddrBits{1'b1}}) clearing_q <= 1'b0;
      end
      // Ready for a voxel in a cycle where the one held issues its last update (corner 0) or
      // none is held, and no clear runs.
      ready_q <= !clear_i && !(clearing_q && clear_addr_q != {MapAddrBits{1'b1}}) &&
                 (!have_d || corner_d == 3'b000);
    end
    corner_q <= corner_d;
    if (take) begin
      for (int a = 0; a < 3; a++) own_q[a] <= vox_data_i[a * NB +: NB] >> l_q;
      border_q <= border_in;
      dens_q   <= vox_data_i[3 * NB +: D];
    end
  end
  assign vox_ready_o = ready_q;
  assign busy_o      = clearing_q;

  // ---- read-modify-write: read at issue, write the merged entry the next cycle ----
  logic                   issue;
  logic [MapAddrBits-1:0] issue_addr, raddr;
  logic [NB-1:0]          corner_c [3];
  for (genvar a = 0; a < 3; a++) begin : g_corner
    assign corner_c[a] = own_q[a] - NB'(corner_q[a]);
  end
  assign issue       = have_q && !clearing_q && !clear_i;
  // The entry's bits above MapAddrBits are zero when fits_o.
  assign issue_addr  = MapAddrBits'(dmvr_skip_pkg::entry(SNB'(corner_c[0]), SNB'(corner_c[1]),
                                                         SNB'(corner_c[2]), bits_q[0],
                                                         bits_q[1]));
  assign raddr       = issue ? issue_addr : rd_addr_i;

  logic                   upd_q;          // an update reads its entry now
  logic [MapAddrBits-1:0] upd_addr_q;
  logic [D-1:0]           upd_dens_q;
  logic                   wrote_q;        // the update written at the last edge, for forwarding
  logic [MapAddrBits-1:0] wrote_addr_q;
  logic [2*D-1:0]         wrote_data_q;
  logic [2*D-1:0]         ram_q, old, merged;
  logic                   we;
  logic [MapAddrBits-1:0] waddr;
  logic [2*D-1:0]         wdata;

  // The entry as the RAM read it, or as the previous update wrote it at the same edge.
  assign old    = wrote_q && wrote_addr_q == upd_addr_q ? wrote_data_q : ram_q;
  assign merged = {old[D +: D] > upd_dens_q ? old[D +: D] : upd_dens_q,
                   old[0 +: D] < upd_dens_q ? old[0 +: D] : upd_dens_q};
  always_comb begin
    we    = 1'b0;
    waddr = tab_addr_i;
    wdata = tab_data_i;
    if (clearing_q) begin
      we    = 1'b1;
      waddr = clear_addr_q;
      wdata = {{D{1'b0}}, {D{1'b1}}};
    end else if (upd_q && !clear_i) begin
      we    = 1'b1;
      waddr = upd_addr_q;
      wdata = merged;
    end else if (tab_we_i) begin
      we = 1'b1;
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      upd_q   <= 1'b0;
      wrote_q <= 1'b0;
    end else begin
      upd_q   <= issue;
      wrote_q <= upd_q && !clearing_q && !clear_i;
    end
    upd_addr_q   <= issue_addr;
    upd_dens_q   <= dens_q;
    wrote_addr_q <= upd_addr_q;
    wrote_data_q <= merged;
  end

  // The same RAM twice, as the attribute cannot take a parameter.
  if (BlockRam) begin : g_block
    (* ram_style = "block" *)
    logic [2*D-1:0] ranges [2**MapAddrBits];
    always_ff @(posedge clk_i) begin
      if (we) ranges[waddr] <= wdata;
      ram_q <= ranges[raddr];
    end
  end else begin : g_distributed
    (* ram_style = "distributed" *)
    logic [2*D-1:0] ranges [2**MapAddrBits];
    always_ff @(posedge clk_i) begin
      if (we) ranges[waddr] <= wdata;
      ram_q <= ranges[raddr];
    end
  end
  assign rd_data_o = ram_q;

`ifndef SYNTHESIS
  VoxHold: assert property (@(posedge clk_i) disable iff (rst_i)
             vox_valid_i && !vox_ready_o |=> vox_valid_i && $stable(vox_data_i));
  TableAlone: assert property (@(posedge clk_i) disable iff (rst_i)
             tab_we_i |-> !have_q && !upd_q && !clearing_q && !clear_i);
`endif

endmodule

`default_nettype wire
