// dmvr_rpu: the ray processing unit, one pipeline: ray caster, sample addressing with its
// reorder buffer, interpolation, MIP reduction, classification, shading, compositing.
//   Latency   : a frame: start -> width x height pixels out in raster order
//   Interfaces: reg_* host register port (docs/interfaces.md §8.9), req_*/rsp_* the memory
//               port (§8.8), dl_* the downloaded voxels (valid/ready, for space leaping's
//               ranges), pix_* frame out (valid/ready), busy_o
//   Model     : cpp_model/src/fixed/pipeline.cpp  dmvr::render_ray_fixed() for every pixel
//               (bit-exact, and the architectural counts)
//   Test      : tests/system/test_rtl_render.cpp (dmvr render --model rtl against fixed)
// Purpose: the composition of DESIGN §2.2 behind the hardware's own interfaces, so the harness
//   drives only registers, table loads, the voxel download, the memory port and frame out.
//   Registers: reg_we_i writes reg_wdata_i to word reg_addr_i (dmvr_rpu_pkg: register r at words
//   2r, 2r + 1); reg_rdata_o is the word at reg_addr_i, registered (one cycle after the
//   address). A write of REG_CONTROL bit 0 starts a frame; a write of REG_TABLE_WRITE's low word
//   writes REG_TABLE_DATA into entry [23:0] of table [27:24]. While busy, writes other than to
//   REG_CONTROL are ignored and set the sticky STATUS_WRITE_WHILE_BUSY (cleared by a start); a
//   start with WIDTH or HEIGHT 0, RAY_SLOTS outside 1..RaySlots or RAY_GANG above RAY_SLOTS
//   is refused and sets STATUS_BAD_START (until the next start), as is one with SUBCUBE_LOG2
//   != 0 and MIP, L above DIM_BITS, a grid of more than 2^MAP_ADDR_BITS packed entries, the
//   ranges clearing or last cleared for another SUBCUBE_LOG2 or VOL_DIM.
// Space leaping (docs/interfaces.md §11): dmvr_subcube_ranges gathers the sub-cubes' ranges
//   from dl_* (x, y, z [DIM_BITS each], density [D], LSB first: every voxel once after a
//   CONTROL_CLEAR_RANGES, with SUBCUBE_LOG2 and VOL_DIM those of the frames to come; accepted
//   while no frame runs) or from TABLE_RANGES writes ({hi, lo} of entry index, the back door);
//   dmvr_occupancy_map keeps the TF's opacity != 0 bits from its writes and builds the map at
//   each leaping frame's start (REG_MAP_CYCLES), then the caster starts and leaps;
//   compositing counts the samples leaped before the beats it keeps (REG_SKIPPED).
//   pix_data_o, LSB first: index[26] (py * width + px), rgb[24] (r, g, b), terminated; the
//   pixels in the order their rays end (raster order with one ray in flight).
// Ray queueing (docs/interfaces.md §8.10): up to RAY_SLOTS rays in flight, their samples
// interleaved (in gangs of RAY_GANG rays, RAY_BURST beats of a ray in a row); ctl's ray field is
// {pixel index, slot}, the units with per-ray state keep it per slot.
// Stop: compositing's ERT pulse goes straight back to the caster, which ends that ray; the
// ray's samples still in the pipeline are dropped by compositing (REG_DISCARDED).
`default_nettype none

module dmvr_rpu #(
  parameter  int unsigned RaySlots  = dmvr_rpu_pkg::RAY_SLOTS_MAX,  // rays in flight at most
  parameter  int unsigned TagBits   = 4,   // memory tags = reorder-buffer slots
  // ctl's `ray`: the slot in the low bits, the pixel index (26 bits) above (§8.10).
  localparam int unsigned SlotBits  = $clog2(RaySlots),
  localparam int unsigned RayBits   = 26 + SlotBits,
  // ctl carries, above `ray`, the samples leaped before the beat; the units between the caster
  // and compositing pass both as one field.
  localparam int unsigned LeapBits  = dmvr_rpu_pkg::LEAP_BITS,
  localparam int unsigned MapBits   = dmvr_rpu_pkg::MAP_ADDR_BITS,
  localparam int unsigned PassBits  = RayBits + LeapBits,
  localparam int unsigned F   = dmvr_fixed_pkg::POS_FRAC,
  localparam int unsigned P   = dmvr_fixed_pkg::POS_INT + F,
  localparam int unsigned PX  = dmvr_fixed_pkg::DIM_BITS + F,
  localparam int unsigned NB  = dmvr_fixed_pkg::DIM_BITS,
  localparam int unsigned DW  = dmvr_fixed_pkg::DIR_FRAC + 3,
  localparam int unsigned W   = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned D   = dmvr_fixed_pkg::DENSITY_BITS,
  localparam int unsigned G   = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned C   = dmvr_fixed_pkg::COLOR_BITS,
  localparam int unsigned A   = dmvr_fixed_pkg::ALPHA_BITS,
  localparam int unsigned Q   = dmvr_fixed_pkg::ACCUM_BITS,
  localparam int unsigned R   = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S   = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned NF  = dmvr_fixed_pkg::NORMAL_FRAC,
  localparam int unsigned SP  = dmvr_fixed_pkg::SPEC_INDEX_BITS,
  localparam int unsigned RAB = dmvr_rpu_pkg::REG_ADDR_BITS,
  localparam int unsigned DlWidth  = 3 * NB + D,
  localparam int unsigned ReqWidth = TagBits + 3 * NB + 4,
  localparam int unsigned RspWidth = TagBits + 8 * 32,
  localparam int unsigned PixWidth = 26 + 24 + 1
) (
  input  logic                clk_i,
  input  logic                rst_i,

  input  logic                reg_we_i,
  input  logic [RAB-1:0]      reg_addr_i,
  input  logic [31:0]         reg_wdata_i,
  output logic [31:0]         reg_rdata_o,

  output logic                req_valid_o,
  input  logic                req_ready_i,
  output logic [ReqWidth-1:0] req_data_o,

  input  logic                rsp_valid_i,
  output logic                rsp_ready_o,
  input  logic [RspWidth-1:0] rsp_data_i,

  input  logic                dl_valid_i,
  output logic                dl_ready_o,
  input  logic [DlWidth-1:0]  dl_data_i,

  output logic                pix_valid_o,
  input  logic                pix_ready_i,
  output logic [PixWidth-1:0] pix_data_o,

  output logic                busy_o
);
  localparam int unsigned CtlWidth  = 3 + PassBits;
  localparam int unsigned CountBits = 48;
  localparam int unsigned RgbaW     = 3 * (C + 1) + (A + 1);
  localparam int unsigned GradW     = 3 * (G + W);
  localparam int unsigned SmpWidth  = 3 * PX + CtlWidth;
  localparam int unsigned VoxWidth  = 3 * (W + 1) + 8 * 32 + CtlWidth;
  localparam int unsigned IntWidth  = (D + W) + GradW + CtlWidth;
  localparam int unsigned ClsWidth  = RgbaW + GradW + CtlWidth;
  localparam int unsigned ShdWidth  = 3 * (C + 1) + (A + 1) + CtlWidth;
  localparam int unsigned CpxWidth  = 3 * 8 + 1 + RayBits;  // dmvr_composite's pixel beat

  // ---- register file ----
  // Each frame register keeps the bits its unit takes (reads give those, zero above; 0 after a
  // reset); CONTROL, TABLE_WRITE (actions), the unmapped ones and the counters keep none here.
  localparam int unsigned TableW = RgbaW > R + 1 ? (RgbaW > NF + 2 ? RgbaW : NF + 2)
                                                 : (R + 1 > NF + 2 ? R + 1 : NF + 2);
  function automatic int unsigned stored_bits(int unsigned r);
    stored_bits = 0;
    if (r == dmvr_rpu_pkg::REG_WIDTH || r == dmvr_rpu_pkg::REG_HEIGHT) stored_bits = 13;
    if (r >= dmvr_rpu_pkg::REG_VOL_DIM && r < dmvr_rpu_pkg::REG_ORG_00) stored_bits = NB + 1;
    if (r >= dmvr_rpu_pkg::REG_ORG_00 && r < dmvr_rpu_pkg::REG_DIR_00) stored_bits = P;
    if (r >= dmvr_rpu_pkg::REG_DIR_00 && r < dmvr_rpu_pkg::REG_STEP_SCALE) stored_bits = DW;
    if (r >= dmvr_rpu_pkg::REG_STEP_SCALE && r < dmvr_rpu_pkg::REG_ERT) stored_bits = F + 5;
    if (r == dmvr_rpu_pkg::REG_ERT) stored_bits = Q + 1;
    if (r == dmvr_rpu_pkg::REG_MODE) stored_bits = dmvr_rpu_pkg::MODE_OCCUPANCY_ZERO + 1;
    if (r >= dmvr_rpu_pkg::REG_LIGHT && r < dmvr_rpu_pkg::REG_KA) stored_bits = NF + 2;
    if (r >= dmvr_rpu_pkg::REG_KA && r < dmvr_rpu_pkg::REG_GRAD_THRESH2) stored_bits = NF + 1;
    if (r == dmvr_rpu_pkg::REG_GRAD_THRESH2) stored_bits = 64;
    if (r == dmvr_rpu_pkg::REG_GMOD_LO) stored_bits = G + W + 3;
    if (r == dmvr_rpu_pkg::REG_GMOD_GAIN) stored_bits = 20;
    if (r == dmvr_rpu_pkg::REG_GMOD_SHIFT) stored_bits = 6;
    if (r == dmvr_rpu_pkg::REG_INTERVAL_COUNT) stored_bits = 4;
    if (r >= dmvr_rpu_pkg::REG_INTERVAL_LO && r < dmvr_rpu_pkg::REG_INTERVAL_RGBA) begin
      stored_bits = D + W + 1;
    end
    if (r >= dmvr_rpu_pkg::REG_INTERVAL_RGBA && r < dmvr_rpu_pkg::REG_TABLE_DATA) begin
      stored_bits = RgbaW;
    end
    if (r == dmvr_rpu_pkg::REG_TABLE_DATA) stored_bits = TableW;
    if (r == dmvr_rpu_pkg::REG_RAY_SLOTS) stored_bits = 32;  // checked whole at the start
    if (r == dmvr_rpu_pkg::REG_RAY_GANG) stored_bits = 32;   // likewise
    if (r == dmvr_rpu_pkg::REG_RAY_BURST) stored_bits = 8;
    if (r == dmvr_rpu_pkg::REG_SUBCUBE_LOG2) stored_bits = 8;  // checked whole at the start
  endfunction

  logic [63:0] regs_q [dmvr_rpu_pkg::REG_CYCLES];  // zero above each register's bits
  logic        busy_q, write_while_busy_q, bad_start_q, start;
  logic [RAB-2:0] reg_index;
  logic [31:0] reg_number;
  logic        table_write;
  // Each table takes the low bits of the entry index and of TABLE_DATA.
  /* verilator lint_off UNUSEDSIGNAL */
  logic [23:0] table_index;
  logic [63:0] table_data;
  /* verilator lint_on UNUSEDSIGNAL */
  logic [3:0]  table_number;

  assign reg_index = reg_addr_i[RAB-1:1];
  assign reg_number = 32'(reg_index);  // for comparisons with the package's int constants
  // A start needs a picture, 1..RaySlots ray slots and, to leap, a map it can build: else it
  // is refused (dmvr_rpu_pkg::STATUS_BAD_START).
  logic start_write, clear_write, control_write, leap, leap_ok, ranges_fit, ranges_busy;
  logic ranges_grid;  // the ranges were last cleared for this SUBCUBE_LOG2 and VOL_DIM
  assign control_write = reg_we_i && reg_number == dmvr_rpu_pkg::REG_CONTROL &&
                         !reg_addr_i[0] && !busy_q;
  assign start_write = control_write && reg_wdata_i[dmvr_rpu_pkg::CONTROL_START];
  assign clear_write = control_write && reg_wdata_i[dmvr_rpu_pkg::CONTROL_CLEAR_RANGES];
  assign leap        = subcube_log2 != '0;
  assign leap_ok     = !leap || (!mip && subcube_log2 <= 8'(NB) && ranges_fit && !ranges_busy &&
                                  ranges_grid);
  assign start = start_write && width != '0 && height != '0 && ray_slots != '0 &&
                 ray_slots <= 32'(RaySlots) && ray_gang <= ray_slots && leap_ok;
  assign table_write = reg_we_i && !busy_q && !reg_addr_i[0] &&
                       reg_number == dmvr_rpu_pkg::REG_TABLE_WRITE;
  assign table_index = reg_wdata_i[23:0];
  assign table_number = reg_wdata_i[27:24];

  for (genvar r = 0; r < dmvr_rpu_pkg::REG_CYCLES; r++) begin : g_reg
    localparam int unsigned Bits = stored_bits(r);
    if (Bits == 0) begin : g_none
      assign regs_q[r] = '0;
    end else begin : g_stored
      logic [Bits-1:0] q;
      logic [63:0]     stored, next;  // a word written, the other kept
      assign stored = 64'(q);
      assign next   = reg_addr_i[0] ? {reg_wdata_i, stored[31:0]} : {stored[63:32], reg_wdata_i};
      always_ff @(posedge clk_i) begin
        if (rst_i) q <= '0;
        else if (reg_we_i && !busy_q && reg_number == r) q <= next[Bits-1:0];
      end
      assign regs_q[r] = stored;
      logic unused_next;
      assign unused_next = ^next;  // the bits above Bits
    end
  end

  // Frame registers as the units take them.
  logic [12:0] width, height;
  logic [31:0] ray_slots, ray_gang;
  logic [3*(NB+1)-1:0] vol_dim;
  logic [3*P-1:0] org_00, org_du, org_dv;
  logic [3*DW-1:0] dir_00, dir_du, dir_dv;
  logic [3*(F+5)-1:0] step_scale;
  logic [3*(NF+2)-1:0] light, half;
  logic [8*(D+W+1)-1:0] interval_lo, interval_hi;
  logic [8*RgbaW-1:0] interval_rgba;
  logic [63:0] mode;
  logic mip;
  logic [7:0] subcube_log2;

  assign width  = regs_q[dmvr_rpu_pkg::REG_WIDTH][12:0];
  assign height = regs_q[dmvr_rpu_pkg::REG_HEIGHT][12:0];
  assign ray_slots = regs_q[dmvr_rpu_pkg::REG_RAY_SLOTS][31:0];
  assign ray_gang  = regs_q[dmvr_rpu_pkg::REG_RAY_GANG][31:0];
  for (genvar a = 0; a < 3; a++) begin : g_axis_regs
    assign vol_dim[a * (NB + 1) +: NB + 1]   = regs_q[dmvr_rpu_pkg::REG_VOL_DIM + a][NB:0];
    assign org_00[a * P +: P]                = regs_q[dmvr_rpu_pkg::REG_ORG_00 + a][P-1:0];
    assign org_du[a * P +: P]                = regs_q[dmvr_rpu_pkg::REG_ORG_DU + a][P-1:0];
    assign org_dv[a * P +: P]                = regs_q[dmvr_rpu_pkg::REG_ORG_DV + a][P-1:0];
    assign dir_00[a * DW +: DW]              = regs_q[dmvr_rpu_pkg::REG_DIR_00 + a][DW-1:0];
    assign dir_du[a * DW +: DW]              = regs_q[dmvr_rpu_pkg::REG_DIR_DU + a][DW-1:0];
    assign dir_dv[a * DW +: DW]              = regs_q[dmvr_rpu_pkg::REG_DIR_DV + a][DW-1:0];
    assign step_scale[a * (F + 5) +: F + 5]  = regs_q[dmvr_rpu_pkg::REG_STEP_SCALE + a][F+4:0];
    assign light[a * (NF + 2) +: NF + 2]     = regs_q[dmvr_rpu_pkg::REG_LIGHT + a][NF+1:0];
    assign half[a * (NF + 2) +: NF + 2]      = regs_q[dmvr_rpu_pkg::REG_HALF + a][NF+1:0];
  end
  for (genvar i = 0; i < 8; i++) begin : g_interval_regs
    localparam int unsigned Lo = dmvr_rpu_pkg::REG_INTERVAL_LO + i;
    localparam int unsigned Hi = dmvr_rpu_pkg::REG_INTERVAL_HI + i;
    localparam int unsigned Rgba = dmvr_rpu_pkg::REG_INTERVAL_RGBA + i;
    assign interval_lo[i * (D + W + 1) +: D + W + 1] = regs_q[Lo][D+W:0];
    assign interval_hi[i * (D + W + 1) +: D + W + 1] = regs_q[Hi][D+W:0];
    assign interval_rgba[i * RgbaW +: RgbaW]         = regs_q[Rgba][RgbaW-1:0];
  end
  assign mode       = regs_q[dmvr_rpu_pkg::REG_MODE];
  assign mip        = mode[dmvr_rpu_pkg::MODE_MIP];
  assign subcube_log2 = regs_q[dmvr_rpu_pkg::REG_SUBCUBE_LOG2][7:0];
  assign table_data = regs_q[dmvr_rpu_pkg::REG_TABLE_DATA];

  // ---- the pipeline ----
  logic                 smp_valid, smp_ready;
  logic [SmpWidth-1:0]  smp_data;
  logic                 vox_valid, vox_ready;
  logic [VoxWidth-1:0]  vox_data;
  logic                 int_valid, int_ready;
  logic [IntWidth-1:0]  int_data;
  logic                 red_valid, red_ready;
  logic [IntWidth-1:0]  red_data;
  logic                 cls_valid, cls_ready;
  logic [ClsWidth-1:0]  cls_data;
  logic                 shd_valid, shd_ready;
  logic [ShdWidth-1:0]  shd_data;
  logic                 cpx_valid, cpx_ready;
  /* verilator lint_off UNUSEDSIGNAL */
  logic [CpxWidth-1:0]  cpx_data;  // its ray's slot bits: frame out takes the pixel index
  /* verilator lint_on UNUSEDSIGNAL */
  logic                 stop;
  logic [RayBits-1:0]   stop_ray;
  /* verilator lint_off UNUSEDSIGNAL */
  logic                 caster_busy;  // the frame is busy until its last pixel instead
  /* verilator lint_on UNUSEDSIGNAL */
  logic [31:0]          rays;
  logic [CountBits-1:0] composited, mip_samples, discarded, skipped;
  // Addressing's own wait counters duplicate the STALLS of its streams.
  /* verilator lint_off UNUSEDSIGNAL */
  logic [TagBits:0]     addr_outstanding;
  logic [31:0]          addr_wait_slot, addr_wait_req;
  /* verilator lint_on UNUSEDSIGNAL */

  // ---- space leaping: the sub-cubes' ranges, the frame's occupancy map ----
  localparam int unsigned LW = dmvr_skip_pkg::LW;
  logic                 map_busy, map_wait_q, caster_start, map_empty, ranges_ready;
  logic [MapBits-1:0]   map_addr, rng_addr;
  logic [2*D-1:0]       rng_data;
  logic [MapBits:0]     empty_subcubes;
  logic [CountBits-1:0] map_cycles_q;
  logic [LW-1:0]        leap_log2;  // 0 when not leaping (or outside 1..DIM_BITS: refused)
  assign leap_log2 = subcube_log2 <= 8'(NB) ? LW'(subcube_log2) : '0;

  dmvr_subcube_ranges #(
    .MapAddrBits(MapBits)
  ) u_subcube_ranges (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .subcube_log2_i(leap_log2),
    .vol_dim_i     (vol_dim),
    .fits_o        (ranges_fit),
    .clear_i       (clear_write),
    .busy_o        (ranges_busy),
    .vox_valid_i   (dl_valid_i && !busy_q),
    .vox_ready_o   (ranges_ready),
    .vox_data_i    (dl_data_i),
    .tab_we_i      (table_write && table_number == 4'(dmvr_rpu_pkg::TABLE_RANGES)),
    .tab_addr_i    (table_index[MapBits-1:0]),
    .tab_data_i    (table_data[2*D-1:0]),
    .rd_addr_i     (rng_addr),
    .rd_data_o     (rng_data)
  );
  assign dl_ready_o = ranges_ready && !busy_q;
  // The grid the ranges were last cleared for: a frame leaps only on that grid.
  logic                cleared_q;
  logic [7:0]          cleared_log2_q;
  logic [3*(NB+1)-1:0] cleared_dim_q;
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      cleared_q <= 1'b0;
    end else if (clear_write) begin
      cleared_q      <= 1'b1;
      cleared_log2_q <= subcube_log2;
      cleared_dim_q  <= vol_dim;
    end
  end
  assign ranges_grid = cleared_q && cleared_log2_q == subcube_log2 && cleared_dim_q == vol_dim;

  dmvr_occupancy_map #(
    .MapAddrBits(MapBits)
  ) u_occupancy_map (
    .clk_i           (clk_i),
    .rst_i           (rst_i),
    .subcube_log2_i  (leap_log2),
    .vol_dim_i       (vol_dim),
    .class_mode_i    (mode[dmvr_rpu_pkg::MODE_INTERVALS]),
    .interval_count_i(regs_q[dmvr_rpu_pkg::REG_INTERVAL_COUNT][3:0]),
    .interval_lo_i   (interval_lo),
    .interval_hi_i   (interval_hi),
    .zero_i          (mode[dmvr_rpu_pkg::MODE_OCCUPANCY_ZERO]),
    .tf_we_i         (table_write && table_number == 4'(dmvr_rpu_pkg::TABLE_TF)),
    .tf_addr_i       (table_index[D-1:0]),
    .tf_opaque_i     (table_data[3 * (C + 1) +: A + 1] != '0),
    .build_i         (start && leap),
    .busy_o          (map_busy),
    .rng_addr_o      (rng_addr),
    .rng_data_i      (rng_data),
    .map_addr_i      (map_addr),
    .map_empty_o     (map_empty),
    .empty_o         (empty_subcubes)
  );

  // A leaping frame's caster starts when the map is built (busy from the cycle after start).
  assign caster_start = (start && !leap) || (map_wait_q && !map_busy);
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      map_wait_q   <= 1'b0;
      map_cycles_q <= '0;
    end else begin
      if (start) begin
        map_wait_q   <= leap;
        map_cycles_q <= '0;
      end else if (map_wait_q) begin
        map_wait_q   <= map_busy;
        map_cycles_q <= map_cycles_q + CountBits'(1);
      end
    end
  end

  dmvr_ray_caster #(
    .RayBits    (RayBits),
    .RaySlots   (RaySlots),
    .LeapBits   (LeapBits),
    .MapAddrBits(MapBits)
  ) u_ray_caster (
    .clk_i       (clk_i),
    .rst_i       (rst_i),
    .width_i     (width),
    .height_i    (height),
    .vol_dim_i   (vol_dim),
    .org_00_i    (org_00),
    .org_du_i    (org_du),
    .org_dv_i    (org_dv),
    .dir_00_i    (dir_00),
    .dir_du_i    (dir_du),
    .dir_dv_i    (dir_dv),
    .step_scale_i(step_scale),
    .ray_slots_i (ray_slots[$clog2(RaySlots + 1)-1:0]),
    .ray_gang_i  (ray_gang[$clog2(RaySlots + 1)-1:0]),
    .ray_burst_i (regs_q[dmvr_rpu_pkg::REG_RAY_BURST][7:0]),
    .seed_we_i   (table_write && table_number == 4'(dmvr_rpu_pkg::TABLE_SEED)),
    .seed_addr_i (table_index[$clog2(3 << (S - 2))-1:0]),
    .seed_data_i (table_data[R:0]),
    .start_i     (caster_start),
    .busy_o      (caster_busy),
    .smp_valid_o (smp_valid),
    .smp_ready_i (smp_ready),
    .smp_data_o  (smp_data),
    .stop_i      (stop),
    .stop_ray_i  (stop_ray),
    .subcube_log2_i(leap_log2),
    .intervals_i (mode[dmvr_rpu_pkg::MODE_INTERVALS]),
    .map_addr_o  (map_addr),
    .map_empty_i (map_empty),
    .rays_o      (rays)
  );

  dmvr_sample_address #(
    .RayBits(PassBits),
    .TagBits(TagBits),
    .RaySlots(RaySlots)
  ) u_sample_address (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .smp_valid_i(smp_valid),
    .smp_ready_o(smp_ready),
    .smp_data_i (smp_data),
    .req_valid_o(req_valid_o),
    .req_ready_i(req_ready_i),
    .req_data_o (req_data_o),
    .rsp_valid_i(rsp_valid_i),
    .rsp_ready_o(rsp_ready_o),
    .rsp_data_i (rsp_data_i),
    .out_valid_o(vox_valid),
    .out_ready_i(vox_ready),
    .out_data_o (vox_data),
    .outstanding_o(addr_outstanding),
    .wait_slot_o  (addr_wait_slot),
    .wait_req_o   (addr_wait_req)
  );

  dmvr_interpolate #(
    .SideWidth(CtlWidth)
  ) u_interpolate (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (vox_valid),
    .in_ready_o (vox_ready),
    .in_data_i  (vox_data),
    .out_valid_o(int_valid),
    .out_ready_i(int_ready),
    .out_data_o (int_data)
  );

  dmvr_mip #(
    .PassWidth(GradW),
    .RayBits  (PassBits),
    .RaySlots (RaySlots),
    .CountBits(CountBits)
  ) u_mip (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .mip_i      (mip),
    .in_valid_i (int_valid),
    .in_ready_o (int_ready),
    .in_data_i  (int_data),
    .out_valid_o(red_valid),
    .out_ready_i(red_ready),
    .out_data_o (red_data),
    .samples_o  (mip_samples)
  );

  dmvr_classify #(
    .RayBits (PassBits),
    .RaySlots(RaySlots)
  ) u_classify (
    .clk_i           (clk_i),
    .rst_i           (rst_i),
    .class_mode_i    (mode[dmvr_rpu_pkg::MODE_INTERVALS]),
    .interval_count_i(regs_q[dmvr_rpu_pkg::REG_INTERVAL_COUNT][3:0]),
    .interval_lo_i   (interval_lo),
    .interval_hi_i   (interval_hi),
    .interval_rgba_i (interval_rgba),
    .tf_we_i         (table_write && table_number == 4'(dmvr_rpu_pkg::TABLE_TF)),
    .tf_addr_i       (table_index[D-1:0]),
    .tf_data_i       (table_data[RgbaW-1:0]),
    .in_valid_i      (red_valid),
    .in_ready_o      (red_ready),
    .in_data_i       (red_data),
    .out_valid_o     (cls_valid),
    .out_ready_i     (cls_ready),
    .out_data_o      (cls_data)
  );

  // MIP classifies the largest density only: no shading, no modulation (§8.7).
  dmvr_shade #(
    .RayBits(PassBits)
  ) u_shade (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .shade_i       (mode[dmvr_rpu_pkg::MODE_SHADE] & ~mip),
    .gmod_i        (mode[dmvr_rpu_pkg::MODE_GMOD] & ~mip),
    .refl_map_i    (mode[dmvr_rpu_pkg::MODE_REFL_MAP] & ~mip),
    .light_i       (light),
    .half_i        (half),
    .ka_i          (regs_q[dmvr_rpu_pkg::REG_KA][NF:0]),
    .kd_i          (regs_q[dmvr_rpu_pkg::REG_KD][NF:0]),
    .ks_i          (regs_q[dmvr_rpu_pkg::REG_KS][NF:0]),
    .grad_thresh2_i(regs_q[dmvr_rpu_pkg::REG_GRAD_THRESH2]),
    .gmod_lo_i     (regs_q[dmvr_rpu_pkg::REG_GMOD_LO][G+W+2:0]),
    .gmod_gain_i   (regs_q[dmvr_rpu_pkg::REG_GMOD_GAIN][19:0]),
    .gmod_shift_i  (regs_q[dmvr_rpu_pkg::REG_GMOD_SHIFT][5:0]),
    .spec_we_i     (table_write && table_number == 4'(dmvr_rpu_pkg::TABLE_SPEC)),
    .spec_addr_i   (table_index[SP:0]),
    .spec_data_i   (table_data[NF:0]),
    .seed_we_i     (table_write && table_number == 4'(dmvr_rpu_pkg::TABLE_SEED)),
    .seed_addr_i   (table_index[$clog2(3 << (S - 2))-1:0]),
    .seed_data_i   (table_data[R:0]),
    .refl_we_i     (table_write && (table_number == 4'(dmvr_rpu_pkg::TABLE_REFL_DIFFUSE) ||
                                    table_number == 4'(dmvr_rpu_pkg::TABLE_REFL_SPECULAR))),
    .refl_sel_i    (table_number == 4'(dmvr_rpu_pkg::TABLE_REFL_SPECULAR)),
    .refl_addr_i   (table_index[20:0]),
    .refl_data_i   (table_data[NF+1:0]),
    .in_valid_i    (cls_valid),
    .in_ready_o    (cls_ready),
    .in_data_i     (cls_data),
    .out_valid_o   (shd_valid),
    .out_ready_i   (shd_ready),
    .out_data_o    (shd_data)
  );

  dmvr_composite #(
    .CountBits(CountBits),
    .RayBits  (RayBits),
    .RaySlots (RaySlots),
    .LeapBits (LeapBits)
  ) u_composite (
    .clk_i        (clk_i),
    .rst_i        (rst_i),
    .ert_i        (regs_q[dmvr_rpu_pkg::REG_ERT][Q:0]),
    .mip_i        (mip),
    .in_valid_i   (shd_valid),
    .in_ready_o   (shd_ready),
    .in_data_i    (shd_data),
    .pixel_valid_o(cpx_valid),
    .pixel_ready_i(cpx_ready),
    .pixel_data_o (cpx_data),
    .stop_o       (stop),
    .stop_ray_o   (stop_ray),
    .discarded_o  (discarded),
    .samples_o    (composited),
    .skipped_o    (skipped)
  );

  // ---- frame out: one pixel per ray, the rays' pixels in the order they end ----
  logic [25:0] pixels_out_q, frame_pixels_q;
  logic        pix_fire;
  logic [CountBits-1:0] terminated_q, cycles_q;
  logic [25:0] issued_q;  // rays whose samples have all been issued
  // The units' counters run on; a frame's count is the difference from their value at start.
  logic [CountBits-1:0] composited_at_start_q, mip_samples_at_start_q, discarded_at_start_q;
  logic [CountBits-1:0] skipped_at_start_q;

  assign pix_valid_o = cpx_valid;
  assign cpx_ready   = pix_ready_i;
  assign pix_data_o  = {cpx_data[24:0], cpx_data[25 + SlotBits +: 26]};
  assign pix_fire    = pix_valid_o & pix_ready_i;

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      busy_q             <= 1'b0;
      write_while_busy_q <= 1'b0;
      bad_start_q        <= 1'b0;
      pixels_out_q      <= '0;
      terminated_q       <= '0;
      cycles_q           <= '0;
      issued_q           <= '0;
    end else begin
      if (start_write) bad_start_q <= ~start;
      if (start) begin
        busy_q             <= 1'b1;
        write_while_busy_q <= 1'b0;
        pixels_out_q      <= '0;
        terminated_q       <= '0;
        cycles_q           <= '0;
        issued_q           <= '0;
        frame_pixels_q     <= 26'(width) * 26'(height);
        composited_at_start_q  <= composited;
        mip_samples_at_start_q <= mip_samples;
        discarded_at_start_q   <= discarded;
        skipped_at_start_q     <= skipped;
      end else begin
        if (busy_q) cycles_q <= cycles_q + CountBits'(1);
        if (reg_we_i && busy_q && reg_number != dmvr_rpu_pkg::REG_CONTROL) begin
          write_while_busy_q <= 1'b1;
        end
        if (smp_valid && smp_ready && (smp_data[3 * PX + 1] || smp_data[3 * PX + 2])) begin
          issued_q <= issued_q + 26'(1);
        end
        if (pix_fire) begin
          pixels_out_q <= pixels_out_q + 26'(1);
          terminated_q  <= terminated_q + CountBits'(cpx_data[24]);
          if (pixels_out_q + 26'(1) == frame_pixels_q) busy_q <= 1'b0;
        end
      end
    end
  end
  assign busy_o = busy_q;

  // ---- per stream: stall cycles (a beat waited: valid, not ready) and idle cycles (no beat
  // offered while busy: the producer was starved or still working) ----
  logic [dmvr_rpu_pkg::STREAMS-1:0] stalled, offered;
  logic [CountBits-1:0] stalls_q [dmvr_rpu_pkg::STREAMS];
  logic [CountBits-1:0] idles_q [dmvr_rpu_pkg::STREAMS];
  assign offered[dmvr_rpu_pkg::STREAM_SAMPLE]     = smp_valid;
  assign offered[dmvr_rpu_pkg::STREAM_MEM_REQ]    = req_valid_o;
  assign offered[dmvr_rpu_pkg::STREAM_VOXELS]     = vox_valid;
  assign offered[dmvr_rpu_pkg::STREAM_INTERP]     = int_valid;
  assign offered[dmvr_rpu_pkg::STREAM_REDUCED]    = red_valid;
  assign offered[dmvr_rpu_pkg::STREAM_CLASSIFIED] = cls_valid;
  assign offered[dmvr_rpu_pkg::STREAM_SHADED]     = shd_valid;
  assign offered[dmvr_rpu_pkg::STREAM_PIXEL]      = pix_valid_o;
  assign stalled = offered & ~{pix_ready_i, shd_ready, cls_ready, red_ready, int_ready,
                               vox_ready, req_ready_i, smp_ready};
  for (genvar i = 0; i < dmvr_rpu_pkg::STREAMS; i++) begin : g_stream_counters
    always_ff @(posedge clk_i) begin
      if (rst_i || start) begin
        stalls_q[i] <= '0;
        idles_q[i]  <= '0;
      end else begin
        if (stalled[i]) stalls_q[i] <= stalls_q[i] + CountBits'(1);
        if (busy_q && !offered[i]) idles_q[i] <= idles_q[i] + CountBits'(1);
      end
    end
  end

  // ---- register read ----
  localparam int unsigned Stalls  = dmvr_rpu_pkg::REG_STALLS;
  localparam int unsigned Idles   = dmvr_rpu_pkg::REG_IDLES;
  localparam int unsigned Streams = dmvr_rpu_pkg::STREAMS;
  logic [63:0] read_value;
  logic [CountBits-1:0] frame_composited, frame_mip_samples, frame_discarded, frame_skipped;
  assign frame_composited  = composited - composited_at_start_q;
  assign frame_mip_samples = mip_samples - mip_samples_at_start_q;
  assign frame_discarded   = discarded - discarded_at_start_q;
  assign frame_skipped     = skipped - skipped_at_start_q;
  always_comb begin
    read_value = '0;
    if (reg_number < dmvr_rpu_pkg::REG_CYCLES) read_value = regs_q[reg_index];
    case (reg_number)
      dmvr_rpu_pkg::REG_CONTROL: begin
        read_value[dmvr_rpu_pkg::STATUS_BUSY]             = busy_q;
        read_value[dmvr_rpu_pkg::STATUS_WRITE_WHILE_BUSY] = write_while_busy_q;
        read_value[dmvr_rpu_pkg::STATUS_BAD_START]        = bad_start_q;
        read_value[dmvr_rpu_pkg::STATUS_RANGES_BUSY]      = ranges_busy;
      end
      dmvr_rpu_pkg::REG_CYCLES:     read_value = 64'(cycles_q);
      dmvr_rpu_pkg::REG_SAMPLES:
        read_value = mip ? 64'(frame_mip_samples) : 64'(frame_composited);
      dmvr_rpu_pkg::REG_RAYS:       read_value = 64'(rays);
      dmvr_rpu_pkg::REG_TERMINATED: read_value = 64'(terminated_q);
      dmvr_rpu_pkg::REG_DISCARDED:  read_value = 64'(frame_discarded);
      dmvr_rpu_pkg::REG_PIXELS:     read_value = 64'(pixels_out_q);
      dmvr_rpu_pkg::REG_ISSUED:     read_value = 64'(issued_q);
      dmvr_rpu_pkg::REG_SKIPPED:    read_value = 64'(frame_skipped);
      dmvr_rpu_pkg::REG_EMPTY_SUBCUBES: read_value = 64'(empty_subcubes);  // the last map's
      dmvr_rpu_pkg::REG_MAP_CYCLES: read_value = 64'(map_cycles_q);
      default: begin
        if (reg_number >= Stalls && reg_number < Stalls + Streams) begin
          read_value = 64'(stalls_q[reg_number - Stalls]);
        end
        if (reg_number >= Idles && reg_number < Idles + Streams) begin
          read_value = 64'(idles_q[reg_number - Idles]);
        end
      end
    endcase
  end
  always_ff @(posedge clk_i) begin
    reg_rdata_o <= reg_addr_i[0] ? read_value[63:32] : read_value[31:0];
  end

endmodule

`default_nettype wire
