// dmvr_displace_raster: the ordinary raster pipeline of the dual-pipeline variant (DESIGN §5):
// the scan unit with nothing to displace, so that its walkers and span find the pixel centres
// inside each triangle of the displaced mesh and interpolate z there.
//   Latency   : dmvr_displace_scan's
//   Interfaces: tri_* screen triangles (valid/ready), frag_* fragments (valid/ready), frame
//               registers, status and counters
//   Model     : cpp_model/include/dmvr/scan_displace.h  dmvr::fixed_second_pass_input() into
//               dmvr::scan_displace_unit(): the fragments are its span points (bit-exact)
//   Test      : tests/unit/displace/test_dmvr_displace_scan.cpp (the variants)
// Purpose: docs/interfaces.md §12.7. Tied off: screen-linear interpolation, a map of one texel
//   of 0 answered the cycle after each request, u = v = 0, q = 1 and H of Q = 0 (with d = 0 a
//   point is its base). tri_data_i, LSB first: three vertices, each sx[SB], sy[SB], z[UB]. A
//   fragment, LSB first: its pixel's column [13], row [13] and z [UB]. The unit's other points
//   and its triangles are dropped.
`default_nettype none

module dmvr_displace_raster #(
  parameter  int unsigned ChainDepth = 1024,
  parameter  int unsigned PointDepth = 64,
  parameter  int unsigned PendDepth  = 8,
  // Derived, do not override.
  localparam int unsigned SB         = dmvr_displace_pkg::SCREEN_BITS,
  localparam int unsigned UB         = dmvr_displace_pkg::UNIT_BITS,
  localparam int unsigned HB         = dmvr_displace_pkg::HOMOG_BITS,
  localparam int unsigned M          = dmvr_displace_pkg::MAP_SIDE_BITS,
  localparam int unsigned XB         = dmvr_displace_pkg::TEXEL_BITS,
  localparam int unsigned SideBits   = $clog2(dmvr_displace_pkg::MAX_IMAGE_SIDE + 1),
  localparam int unsigned PixelBits  = $clog2(dmvr_displace_pkg::MAX_IMAGE_SIDE),
  localparam int unsigned InBits     = 2 * SB + UB,
  localparam int unsigned FragBits   = 2 * PixelBits + UB,
  localparam int unsigned PointBits  = 4 * HB + dmvr_displace_pkg::ROLE_BITS +
                                       dmvr_displace_pkg::CROSSING_BITS
) (
  input  logic                  clk_i,
  input  logic                  rst_i,

  input  logic [SideBits-1:0]   width_i,
  input  logic [SideBits-1:0]   height_i,

  input  logic                  tri_valid_i,
  output logic                  tri_ready_o,
  input  logic [3*InBits-1:0]   tri_data_i,

  output logic                  frag_valid_o,
  input  logic                  frag_ready_i,
  output logic [FragBits-1:0]   frag_data_o,

  output logic                  idle_o,
  output logic                  error_o,
  output logic                  overflow_o,
  output logic [31:0]           scanned_o,
  output logic [31:0]           degenerate_o,
  output logic [31:0]           rows_o
);

  localparam int unsigned VertexBits = 2 * SB + 4 * UB + 4 * HB;
  localparam int unsigned XYShift    = dmvr_displace_pkg::HOMOG_XY_FRAC_BITS;
  localparam logic [UB-1:0] UnitOne  = UB'(1) << dmvr_displace_pkg::UNIT_FRAC_BITS;

  // Each vertex: sx, sy, z as given; q one unit; u, v and H of Q zero.
  logic [3*VertexBits-1:0] scan_tri;
  for (genvar k = 0; k < 3; k++) begin : g_vertex
    assign scan_tri[k*VertexBits +: VertexBits] =
        {{4 * HB{1'b0}}, {2 * UB{1'b0}}, UnitOne, tri_data_i[k*InBits +: InBits]};
  end

  // The texture port: every request answered the next cycle with texels 0, in order (the
  // point unit has at most PendDepth outstanding).
  logic                                  tex_req_valid, tex_rsp_ready;
  logic [4*M-1:0]                        unused_taps;
  logic [$clog2(PendDepth + 1)-1:0]     outstanding_q;
  always_ff @(posedge clk_i) begin
    if (rst_i) outstanding_q <= '0;
    else outstanding_q <= outstanding_q + $bits(outstanding_q)'(tex_req_valid) -
                          $bits(outstanding_q)'(tex_rsp_ready && outstanding_q != '0);
  end

  logic                 pts_valid, pts_ready;
  logic [PointBits-1:0] pts_data;
  logic [95:0]          unused_tris;
  logic                 unused_tris_valid;

  dmvr_displace_scan #(
    .ChainDepth(ChainDepth),
    .PendDepth (PendDepth),
    .PointDepth(PointDepth)
  ) u_scan (
    .clk_i          (clk_i),
    .rst_i          (rst_i),
    .perspective_i  (1'b0),
    .wrap_u_i       (1'b0),
    .width_i        (width_i),
    .height_i       (height_i),
    .map_width_i    ((M + 1)'(1)),
    .map_height_i   ((M + 1)'(1)),
    .tri_valid_i    (tri_valid_i),
    .tri_ready_o    (tri_ready_o),
    .tri_data_i     (scan_tri),
    .tex_req_valid_o(tex_req_valid),
    .tex_req_ready_i(1'b1),
    .tex_req_data_o (unused_taps),
    .tex_rsp_valid_i(outstanding_q != '0),
    .tex_rsp_ready_o(tex_rsp_ready),
    .tex_rsp_data_i ({4 * XB{1'b0}}),
    .pts_valid_o    (pts_valid),
    .pts_ready_i    (pts_ready),
    .pts_data_o     (pts_data),
    .tris_valid_o   (unused_tris_valid),
    .tris_ready_i   (1'b1),
    .tris_data_o    (unused_tris),
    .idle_o         (idle_o),
    .error_o        (error_o),
    .overflow_o     (overflow_o),
    .scanned_o      (scanned_o),
    .degenerate_o   (degenerate_o),
    .rows_o         (rows_o)
  );

  // Span points are the fragments: H = (sx, sy, z, 1) at pixel centres, so the pixel is H.x
  // and H.y without their fraction.
  logic is_span;
  assign is_span = pts_data[4*HB +: dmvr_displace_pkg::ROLE_BITS] == dmvr_displace_pkg::ROLE_SPAN;
  assign frag_valid_o = pts_valid && is_span;
  assign pts_ready    = frag_ready_i || !is_span;
  assign frag_data_o  = {pts_data[2*HB +: UB],
                         pts_data[HB + XYShift +: PixelBits],
                         pts_data[XYShift +: PixelBits]};

  logic unused;
  assign unused = ^{unused_taps, unused_tris, unused_tris_valid, pts_data};

endmodule

`default_nettype wire
