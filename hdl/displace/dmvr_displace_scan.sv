// dmvr_displace_scan: the scan displacement unit (DESIGN §5, thesis chapter 3): screen
// triangles in, the displaced mesh out as numbered points and triangles of those numbers,
// which the host joins (dmvr::join_scan_stream).
//   Latency   : per region, its points through dmvr_displace_point and its triangulation in
//               dmvr_displace_emitter; one triangle at a time
//   Interfaces: tri_* screen triangles (valid/ready), tex_* the displacement map's texture port
//               (dmvr_displace_point's), pts_* points, tris_* triangles (valid/ready), frame
//               registers, status and counters
//   Model     : cpp_model/include/dmvr/fixed/scan_displace.h  dmvr::scan_displace_unit()
//               (bit-exact: the same points and triangles in the same order)
//   Test      : tests/unit/displace/test_dmvr_displace_scan.cpp
// Purpose: docs/interfaces.md §12.6. dmvr_displace_control sets up each triangle and walks it
//   region by region, sending point jobs to dmvr_displace_point and steps to
//   dmvr_displace_emitter, which sends the points and triangulates the regions. A FIFO of
//   PointDepth points lets the point unit run on while the emitter triangulates, and the
//   control takes each row end's sample (tagged in its job) as soon as the point unit has it
//   (dmvr_displace_point's tagged_*).
//   idle_o: nothing in flight and no triangle waiting. error_o (sticky): the control's check
//   failed; overflow_o (sticky): a row, a side or a region's corners exceeded the emitter's
//   capacity. Either makes the frame's mesh wrong, and the host refuses it.
`default_nettype none

module dmvr_displace_scan #(
  parameter  int unsigned ChainDepth = 1024,  // dmvr_displace_emitter's
  parameter  int unsigned PendDepth  = 8,     // dmvr_displace_point's texture requests
  parameter  int unsigned PointDepth = 64,    // points between the point unit and the emitter
  // Derived, do not override.
  localparam int unsigned SB         = dmvr_displace_pkg::SCREEN_BITS,
  localparam int unsigned UB         = dmvr_displace_pkg::UNIT_BITS,
  localparam int unsigned HB         = dmvr_displace_pkg::HOMOG_BITS,
  localparam int unsigned S          = dmvr_displace_pkg::SAMPLE_BITS,
  localparam int unsigned M          = dmvr_displace_pkg::MAP_SIDE_BITS,
  localparam int unsigned XB         = dmvr_displace_pkg::TEXEL_BITS,
  localparam int unsigned SideBits   = $clog2(dmvr_displace_pkg::MAX_IMAGE_SIDE + 1),
  localparam int unsigned VertexBits = 2 * SB + 4 * UB + 4 * HB,
  localparam int unsigned PointBits  = 4 * HB + dmvr_displace_pkg::ROLE_BITS +
                                       dmvr_displace_pkg::CROSSING_BITS
) (
  input  logic                    clk_i,
  input  logic                    rst_i,

  input  logic                    perspective_i,
  input  logic                    wrap_u_i,
  input  logic [SideBits-1:0]     width_i,
  input  logic [SideBits-1:0]     height_i,
  input  logic [M:0]              map_width_i,
  input  logic [M:0]              map_height_i,

  input  logic                    tri_valid_i,
  output logic                    tri_ready_o,
  input  logic [3*VertexBits-1:0] tri_data_i,

  output logic                    tex_req_valid_o,
  input  logic                    tex_req_ready_i,
  output logic [4*M-1:0]          tex_req_data_o,
  input  logic                    tex_rsp_valid_i,
  output logic                    tex_rsp_ready_o,
  input  logic [4*XB-1:0]         tex_rsp_data_i,

  output logic                    pts_valid_o,
  input  logic                    pts_ready_i,
  output logic [PointBits-1:0]    pts_data_o,

  output logic                    tris_valid_o,
  input  logic                    tris_ready_i,
  output logic [95:0]             tris_data_o,

  output logic                    idle_o,
  output logic                    error_o,
  output logic                    overflow_o,
  output logic [31:0]             scanned_o,
  output logic [31:0]             degenerate_o,
  output logic [31:0]             rows_o
);

  localparam int unsigned JobBits  = 5 * SB + 2 * SB + 1 + 3 + 2 * S + 2;
  localparam int unsigned OutBits  = S + 4 * HB + 2;  // the point unit's: sample, H, tag
  localparam int unsigned EmitBits = SB + 4 * HB;     // the emitter's: sx, H
  localparam int unsigned StepBits = dmvr_displace_pkg::STEP_BITS;

  logic                c2p_valid, c2p_ready, c2e_valid, c2e_ready, p2f_valid, p2f_ready;
  logic                f2e_valid, f2e_ready;
  logic [JobBits-1:0]  c2p_data;
  logic [StepBits-1:0] c2e_data;
  logic [OutBits-1:0]  p2f_data;
  logic [EmitBits-1:0] f2e_data;
  logic                control_idle, emitter_idle;
  // A row end's sample (its job is tagged), as soon as the point unit has it.
  logic                row_valid;
  logic [2+S-1:0]      row_data;

  dmvr_displace_control u_control (
    .clk_i        (clk_i),
    .rst_i        (rst_i),
    .perspective_i(perspective_i),
    .wrap_u_i     (wrap_u_i),
    .width_i      (width_i),
    .height_i     (height_i),
    .tri_valid_i  (tri_valid_i),
    .tri_ready_o  (tri_ready_o),
    .tri_data_i   (tri_data_i),
    .job_valid_o  (c2p_valid),
    .job_ready_i  (c2p_ready),
    .job_data_o   (c2p_data),
    .step_valid_o (c2e_valid),
    .step_ready_i (c2e_ready),
    .step_data_o  (c2e_data),
    .row_valid_i  (row_valid),
    .row_right_i  (row_data[S+1]),
    .row_sample_i (row_data[S-1:0]),
    .idle_o       (control_idle),
    .error_o      (error_o),
    .scanned_o    (scanned_o),
    .degenerate_o (degenerate_o),
    .rows_o       (rows_o)
  );

  dmvr_displace_point #(
    .TagBits  (2),
    .PendDepth(PendDepth)
  ) u_point (
    .clk_i          (clk_i),
    .rst_i          (rst_i),
    .perspective_i  (perspective_i),
    .wrap_u_i       (wrap_u_i),
    .map_width_i    (map_width_i),
    .map_height_i   (map_height_i),
    .in_valid_i     (c2p_valid),
    .in_ready_o     (c2p_ready),
    .in_data_i      (c2p_data),
    .tex_req_valid_o(tex_req_valid_o),
    .tex_req_ready_i(tex_req_ready_i),
    .tex_req_data_o (tex_req_data_o),
    .tex_rsp_valid_i(tex_rsp_valid_i),
    .tex_rsp_ready_o(tex_rsp_ready_o),
    .tex_rsp_data_i (tex_rsp_data_i),
    .out_valid_o    (p2f_valid),
    .out_ready_i    (p2f_ready),
    .out_data_o     (p2f_data),
    .tagged_valid_o (row_valid),
    .tagged_data_o  (row_data)
  );

  logic [$clog2(PointDepth + 1)-1:0] unused_level;
  dmvr_fifo_sync #(
    .Width(EmitBits),
    .Depth(PointDepth)
  ) u_points (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (p2f_valid),
    .in_ready_o (p2f_ready),
    .in_data_i  ({p2f_data[S +: 4 * HB], p2f_data[0 +: SB]}),
    .out_valid_o(f2e_valid),
    .out_ready_i(f2e_ready),
    .out_data_o (f2e_data),
    .level_o    (unused_level)
  );

  dmvr_displace_emitter #(
    .ChainDepth(ChainDepth)
  ) u_emitter (
    .clk_i       (clk_i),
    .rst_i       (rst_i),
    .step_valid_i(c2e_valid),
    .step_ready_o(c2e_ready),
    .step_data_i (c2e_data),
    .pt_valid_i  (f2e_valid),
    .pt_ready_o  (f2e_ready),
    .pt_data_i   (f2e_data),
    .out_valid_o (pts_valid_o),
    .out_ready_i (pts_ready_i),
    .out_data_o  (pts_data_o),
    .tri_valid_o (tris_valid_o),
    .tri_ready_i (tris_ready_i),
    .tri_data_o  (tris_data_o),
    .idle_o      (emitter_idle),
    .overflow_o  (overflow_o)
  );

  assign idle_o = control_idle && emitter_idle;

  // The emitter takes a point's sx and H; its sample's other fields and its tag came earlier.
  logic unused;
  assign unused = ^{unused_level, p2f_data[S-1:SB], p2f_data[S+4*HB +: 2]};

endmodule

`default_nettype wire
