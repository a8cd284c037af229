// dmvr_displace_emitter: the scan displacement unit's mesh emitter: it numbers and sends the
// displaced points, gathers each region's boundary from the control's steps, and triangulates
// the region between two of its corners.
//   Latency   : a point in -> out 1 cycle; per region, after its last step, a copy of one
//               cycle per boundary point (and one per chain), then, while the next region's
//               steps come in, one cycle per pair of corners, five to start the walk and one
//               per triangle
//   Interfaces: step_* the control's steps (valid/ready), pt_* dmvr_displace_point's points
//               (valid/ready), out_* the point stream, tri_* the triangle stream (valid/ready)
//   Model     : cpp_model/include/dmvr/scan_control.h  dmvr::ScanControl::triangulate(),
//               triangulate_loop()   (bit-exact, through dmvr_displace_scan's test)
//   Test      : tests/unit/displace/test_dmvr_displace_scan.cpp
// Purpose: docs/interfaces.md §12.6, with HB = HOMOG_BITS.
//   step_data_i: a dmvr_displace_pkg::displace_step_t. pt_data_i, LSB first: the point's screen
//   x [SCREEN_BITS] (its sample's sx) and H [4 x HB].
//   out_data_o, LSB first: H[4 x HB] (x, y, z, w), role[ROLE_BITS], crossing[CROSSING_BITS];
//   points are numbered from 0 after reset in the order sent.
//   tri_data_o, LSB first: the numbers of a triangle's points a, b, c [3 x 32], turned as the
//   base triangle.
//   A region's boundary, clockwise, is the upper row (the last region's lower row, or T), the
//   right side's points, the lower row from right to left and the left side's points upwards.
//   Two vertices next to each other with equal points are one: the later goes, its lines
//   joining the earlier's. Corners are the points that share no line with both neighbours (at
//   most 8, else overflow_o); the triangulation joins the two paths between the corners S and
//   E with the most points between them on the shorter path, S making one triangle, both paths
//   reaching E together, and steps following x between.
//   overflow_o (sticky until reset): a row or side of more than ChainDepth points, or a region
//   of more than 8 corners; the mesh is then wrong and the host refuses it.
`default_nettype none

module dmvr_displace_emitter #(
  parameter  int unsigned ChainDepth = 1024,  // points of a row or a side, power of two >= 2
  // Derived, do not override: the stream widths.
  localparam int unsigned SB         = dmvr_displace_pkg::SCREEN_BITS,
  localparam int unsigned HB         = dmvr_displace_pkg::HOMOG_BITS,
  localparam int unsigned StepBits   = dmvr_displace_pkg::STEP_BITS,
  localparam int unsigned PointBits  = 4 * HB + dmvr_displace_pkg::ROLE_BITS +
                                       dmvr_displace_pkg::CROSSING_BITS
) (
  input  logic                 clk_i,
  input  logic                 rst_i,

  input  logic                 step_valid_i,
  output logic                 step_ready_o,
  input  logic [StepBits-1:0]  step_data_i,

  input  logic                 pt_valid_i,
  output logic                 pt_ready_o,
  input  logic [SB+4*HB-1:0]   pt_data_i,

  output logic                 out_valid_o,
  input  logic                 out_ready_i,
  output logic [PointBits-1:0] out_data_o,

  output logic                 tri_valid_o,
  input  logic                 tri_ready_i,
  output logic [95:0]          tri_data_o,

  output logic                 idle_o,
  output logic                 overflow_o
);

  if (ChainDepth < 2 || (ChainDepth & (ChainDepth - 1)) != 0) begin : g_bad_depth
    $error("dmvr_displace_emitter: ChainDepth must be a power of two >= 2");
  end

  localparam int unsigned CA        = $clog2(ChainDepth);
  localparam int unsigned PA        = CA + 2;  // the region's boundary: up to 4 chains
  localparam int unsigned Corners   = 8;
  localparam logic [1:0]  NoVertex  = 2'd3;
  localparam int unsigned EntryBits = 2 + 5 + SB + 32;
  localparam int unsigned PolyBits  = SB + 32;  // an entry's x and number

  // A point of a region's boundary.
  typedef struct packed {
    logic [1:0]           vertex;  // 0, 1, 2 for T, M, B, else NoVertex
    logic [4:0]           lines;
    logic signed [SB-1:0] x;
    logic [31:0]          number;
  } entry_t;

  dmvr_displace_pkg::displace_step_t step;
  logic signed [SB-1:0]              pt_x;
  logic [4*HB-1:0]                   pt_point;
  assign step     = step_data_i;
  assign pt_x     = pt_data_i[0 +: SB];
  assign pt_point = pt_data_i[SB +: 4 * HB];

  // ---- the chains: rows (two halves, the upper row and the lower row), right and left sides --
  logic [EntryBits-1:0] rows_q  [2*ChainDepth];
  logic [EntryBits-1:0] right_q [ChainDepth];
  logic [EntryBits-1:0] left_q  [ChainDepth];
  logic [PolyBits-1:0]  poly_q  [4*ChainDepth];
  logic                 upper_half_q;  // the half of rows_q holding the upper row
  logic [CA:0]          n_upper_q, n_right_q, n_lower_q, n_left_q;
  entry_t               right_end_q;   // the lower row's right end, last in the row
  logic                 has_right_end_q;

  // The triangle's vertices: numbers, x and points (their bits, for joining).
  logic [31:0]          vertex_number_q [3];
  logic signed [SB-1:0] vertex_x_q      [3];
  logic [4*HB-1:0]      vertex_point_q  [3];
  logic                 flip_q;
  logic [31:0]          number_q;  // the next point's

  // same[4·a + b]: vertices a and b have equal points (the host joins them).
  logic [15:0] same;
  for (genvar a = 0; a < 4; a++) begin : g_same_a
    for (genvar b = 0; b < 4; b++) begin : g_same_b
      if (a < 3 && b < 3) begin : g_pair
        assign same[4 * a + b] = vertex_point_q[a] == vertex_point_q[b];
      end else begin : g_none
        assign same[4 * a + b] = 1'b0;
      end
    end
  end
  function automatic logic joined(input logic [15:0] same_v, input logic [1:0] a,
                                  input logic [1:0] b);
    joined = same_v[{a, b}];
  endfunction

  // ---- state: the gathering of a region (its steps, then its boundary copied into poly_q),
  // and the triangulation of the last one copied, which runs while the next is gathered ----
  typedef enum logic [2:0] {
    Steps,       // take steps and points
    AppendEnd,   // the lower row's right end goes last
    Copy,        // the boundary in order, joined vertices merged, into poly_q, and its corners
    CopyLast,
    Corners3     // the corners whose neighbourhood holds the first point: 0, 1 and n - 1
  } state_e;
  state_e state_q;
  typedef enum logic [1:0] {
    WalkIdle,
    Select,
    WalkRead,
    WalkStep
  } walk_e;
  walk_e walk_q;
  // A region copied and to triangulate (poly_q holds it), a pulse from the gathering.
  logic walk_start;
  logic walk_flip_q;  // its triangle's turn

  // ---- outputs ----
  logic out_in_ready, tri_in_ready, tri_push;
  logic [95:0] tri_in;
  logic take_point;
  assign take_point   = state_q == Steps && step_valid_i &&
                        step.kind == dmvr_displace_pkg::STEP_POINT && pt_valid_i && out_in_ready;
  assign pt_ready_o   = take_point;
  // A region's copy waits for the last one's triangulation, which reads poly_q.
  assign step_ready_o = state_q == Steps && step_valid_i &&
                        (step.kind == dmvr_displace_pkg::STEP_POINT ? take_point :
                         step.kind != dmvr_displace_pkg::STEP_REGION || walk_q == WalkIdle);

  dmvr_skid_buffer #(
    .Width(PointBits)
  ) u_points (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (take_point),
    .in_ready_o (out_in_ready),
    .in_data_i  ({step.crossing, step.role, pt_point}),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

  dmvr_skid_buffer #(
    .Width(96)
  ) u_triangles (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (tri_push),
    .in_ready_o (tri_in_ready),
    .in_data_i  (tri_in),
    .out_valid_o(tri_valid_o),
    .out_ready_i(tri_ready_i),
    .out_data_o (tri_data_o)
  );

  assign idle_o       = state_q == Steps && walk_q == WalkIdle && !step_valid_i && !out_valid_o &&
                        !tri_valid_o;

  // ---- the step's boundary entry ----
  entry_t step_entry;
  always_comb begin
    step_entry.vertex = NoVertex;
    step_entry.lines  = step.lines;
    step_entry.x      = pt_x;
    step_entry.number = number_q;
    if (step.kind == dmvr_displace_pkg::STEP_VERTEX) begin
      step_entry.vertex = step.vertex;
      step_entry.x      = vertex_x_q[step.vertex];
      step_entry.number = vertex_number_q[step.vertex];
    end
  end

  // ---- the copy: boundary order is upper row, right side, lower row reversed, left side
  // reversed ----
  logic [1:0]    copy_chain_q;      // the chain being read
  logic [CA:0]   copy_at_q;         // the next read in it (reversed chains count down)
  logic          read_valid_q;      // a read issued last cycle
  logic [1:0]    read_chain_q;
  entry_t        rows_rd_q, right_rd_q, left_rd_q;
  // A boundary point once copied (its lines are the corners' business): x and number.
  typedef struct packed {
    logic signed [SB-1:0] x;
    logic [31:0]          number;
  } poly_t;
  poly_t         poly_rd_q;
  entry_t        copied;
  entry_t        pending_q;
  logic [1:0]    first_vertex_q;   // point 0's vertex (NoVertex if none)
  logic          has_pending_q;
  logic [PA:0]   n_poly_q;          // entries in poly_q

  // ---- corners, the pair, the walk ----
  // A corner shares no line with both its neighbours. The copy finds those of points 2 to
  // n - 2 as it writes them, in order; Corners3 adds 0, 1 and n - 1, whose neighbourhoods hold
  // point 0 (its lines are final only then).
  logic [4:0]    lines_0_q, lines_1_q, lines_2_q;  // points 0, 1 and 2
  logic [4:0]    lines_back2_q, lines_back1_q;  // the last two written
  logic [PA-1:0] corner_q [Corners];            // in order along the boundary
  logic [3:0]    n_corners_q;                   // at most Corners
  logic          corners_over_q;                // the copy found more than Corners
  logic [2:0]    pair_a_q, pair_b_q;
  logic [PA:0]   best_q;
  logic [PA-1:0] s_q, e_q;
  logic [PA:0]   i_q, k_q, nu_q, nl_q;
  // The walk's points: the current and next of each path.
  poly_t         cur_u_q, next_u_q, next_l_q;
  logic [31:0]   cur_l_q;
  logic          rightwards_q;
  logic [2:0]    walk_read_q;       // the walk's first reads: S, E, upper(1), lower(1)
  logic          walk_upper_q;      // which side the last step read for
  logic          walk_fresh_q;      // that read is in poly_rd_q now

  assign copied = read_chain_q == 2'd1 ? right_rd_q : read_chain_q == 2'd3 ? left_rd_q :
                  rows_rd_q;

  // Polygon index arithmetic: at(j) for 0 <= j < 2n.
  function automatic logic [PA-1:0] wrap(input logic [PA+1:0] j, input logic [PA:0] n);
    wrap = PA'(j >= (PA + 2)'(n) ? j - (PA + 2)'(n) : j);
  endfunction

  // The walk's next step (ScanControl::triangulate_loop), one a cycle: the side that stepped
  // last cycle has its next point straight from the read.
  poly_t next_u, next_l;
  assign next_u = walk_fresh_q && walk_upper_q ? poly_rd_q : next_u_q;
  assign next_l = walk_fresh_q && !walk_upper_q ? poly_rd_q : next_l_q;
  logic upper_step;
  always_comb begin
    if (i_q + 1 == nu_q || k_q + 1 == nl_q) upper_step = k_q + 1 == nl_q;
    else if (i_q + 2 == nu_q || k_q + 2 == nl_q) upper_step = i_q + 2 != nu_q;
    else if (i_q + k_q == 1) upper_step = i_q == 0;
    else if (rightwards_q) upper_step = !(next_l.x < next_u.x);
    else upper_step = !(next_u.x < next_l.x);
  end
  logic [31:0] ta, tb, tc;
  assign ta     = cur_u_q.number;
  assign tb     = upper_step ? next_u.number : next_l.number;
  assign tc     = cur_l_q;
  assign tri_in = walk_flip_q ? {tb, tc, ta} : {tc, tb, ta};

  // ---- RAM reads (registered) ----
  logic [CA:0]   rows_ra;
  logic [CA-1:0] right_ra, left_ra;
  logic [PA-1:0] poly_ra;
  always_ff @(posedge clk_i) begin
    rows_rd_q  <= rows_q[rows_ra];
    right_rd_q <= right_q[right_ra];
    left_rd_q  <= left_q[left_ra];
    poly_rd_q  <= poly_q[poly_ra];
  end

  // The copy's read address in its chain (a reversed chain reads below copy_at_q).
  always_comb begin
    rows_ra  = copy_chain_q == 2'd0 ? {upper_half_q, copy_at_q[CA-1:0]} :
               {!upper_half_q, CA'(copy_at_q - (CA + 1)'(1))};
    right_ra = copy_at_q[CA-1:0];
    left_ra  = CA'(copy_at_q - (CA + 1)'(1));
    poly_ra  = '0;
    unique case (walk_q)
      WalkRead: begin
        unique case (walk_read_q)
          3'd0: poly_ra = s_q;
          3'd1: poly_ra = e_q;
          3'd2: poly_ra = wrap((PA + 2)'(s_q) + 1, n_poly_q);
          3'd3: poly_ra = wrap((PA + 2)'(s_q) + (PA + 2)'(n_poly_q) - 1, n_poly_q);
          default: ;
        endcase
      end
      // The side that steps reads its next point: upper(i + 2) or lower(k + 2).
      WalkStep: poly_ra = upper_step ? wrap((PA + 2)'(s_q) + (PA + 2)'(i_q) + 2, n_poly_q) :
                          wrap((PA + 2)'(s_q) + (PA + 2)'(n_poly_q) - (PA + 2)'(k_q) - 2,
                               n_poly_q);
      default: ;
    endcase
  end

  // ---- the sequence ----
  logic overflow_q;
  assign overflow_o = overflow_q;

  // The copy writes the pending point once the next is not joined with it, and the last in
  // CopyLast, unless it is a vertex joined with the first (whose lines then take its own).
  // Then Corners3 completes the corners, and a region of three or more points is
  // triangulated.
  logic closes_on_first, poly_we;
  assign closes_on_first = has_pending_q && n_poly_q != '0 &&
                           joined(same, pending_q.vertex, first_vertex_q);
  assign poly_we = state_q == Copy ? read_valid_q && has_pending_q &&
                                     !joined(same, pending_q.vertex, copied.vertex) :
                   state_q == CopyLast && has_pending_q && !closes_on_first;
  assign walk_start = state_q == Corners3 && n_poly_q >= 3;

  // The corners of Corners3: 0, 1 and n - 1 first, the copy's between, n - 1 last.
  logic          corner_0, corner_1, corner_last;
  logic [1:0]    n_front;
  logic [4:0]    n_all;
  logic [PA-1:0] corners_all [Corners];
  always_comb begin
    corner_0    = (lines_back1_q & lines_0_q & lines_1_q) == '0;
    corner_1    = (lines_0_q & lines_1_q & lines_2_q) == '0;
    corner_last = (lines_back2_q & lines_back1_q & lines_0_q) == '0;
    n_front     = 2'(corner_0) + 2'(corner_1);
    n_all       = 5'(n_corners_q) + 5'(n_front) + 5'(corner_last);
    for (int k = 0; k < Corners; k++) begin
      if (k >= 32'(n_front)) corners_all[k] = corner_q[3'(k) - 3'(n_front)];
      else corners_all[k] = PA'(k == 0 && corner_0 ? 0 : 1);
      if (corner_last && k == 32'(n_corners_q) + 32'(n_front))
        corners_all[k] = PA'(n_poly_q - (PA + 1)'(1));
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      state_q    <= Steps;
      number_q   <= '0;
      overflow_q <= 1'b0;
      n_upper_q  <= '0;
      n_right_q  <= '0;
      n_lower_q  <= '0;
      n_left_q   <= '0;
      has_right_end_q <= 1'b0;
      read_valid_q    <= 1'b0;
    end else begin
      read_valid_q <= 1'b0;
      unique case (state_q)
        Steps: begin
          if (take_point) number_q <= number_q + 1;
          if (step_ready_o) begin
            flip_q <= step.flip;
            unique case (step.kind)
              dmvr_displace_pkg::STEP_REGION: begin
                state_q       <= has_right_end_q ? AppendEnd : Copy;
                copy_chain_q  <= 2'd0;
                copy_at_q     <= '0;
                has_pending_q <= 1'b0;
                n_poly_q      <= '0;
                n_corners_q   <= '0;
                corners_over_q <= 1'b0;
              end
              dmvr_displace_pkg::STEP_TRIANGLE: begin
                n_upper_q <= '0;
                n_right_q <= '0;
                n_lower_q <= '0;
                n_left_q  <= '0;
              end
              default: begin
                unique case (step.place)
                  dmvr_displace_pkg::PLACE_VERTEX: begin
                    vertex_number_q[step.role[1:0]] <= number_q;
                    vertex_x_q[step.role[1:0]]      <= pt_x;
                    vertex_point_q[step.role[1:0]]  <= pt_point;
                    // The first region's upper row is T.
                    if (step.role == dmvr_displace_pkg::ROLE_VERTEX_T) begin
                      rows_q[{upper_half_q, CA'(0)}] <= {2'd0, dmvr_displace_pkg::LINE_TB |
                                                         dmvr_displace_pkg::LINE_TM,
                                                         pt_x, number_q};
                      n_upper_q <= 1;
                    end
                  end
                  dmvr_displace_pkg::PLACE_RIGHT: begin
                    if (n_right_q == (CA + 1)'(ChainDepth)) overflow_q <= 1'b1;
                    else begin
                      right_q[n_right_q[CA-1:0]] <= step_entry;
                      n_right_q <= n_right_q + 1;
                    end
                  end
                  dmvr_displace_pkg::PLACE_LEFT: begin
                    if (n_left_q == (CA + 1)'(ChainDepth)) overflow_q <= 1'b1;
                    else begin
                      left_q[n_left_q[CA-1:0]] <= step_entry;
                      n_left_q <= n_left_q + 1;
                    end
                  end
                  dmvr_displace_pkg::PLACE_LOW_L: begin
                    rows_q[{!upper_half_q, CA'(0)}] <= step_entry;
                    n_lower_q <= 1;
                  end
                  dmvr_displace_pkg::PLACE_LOW_R: begin
                    right_end_q     <= step_entry;
                    has_right_end_q <= 1'b1;
                  end
                  default: begin  // PLACE_SPAN
                    if (n_lower_q >= (CA + 1)'(ChainDepth - 1)) overflow_q <= 1'b1;
                    else begin
                      rows_q[{!upper_half_q, n_lower_q[CA-1:0]}] <= step_entry;
                      n_lower_q <= n_lower_q + 1;
                    end
                  end
                endcase
              end
            endcase
          end
        end

        AppendEnd: begin
          rows_q[{!upper_half_q, n_lower_q[CA-1:0]}] <= right_end_q;
          n_lower_q       <= n_lower_q + 1;
          has_right_end_q <= 1'b0;
          state_q         <= Copy;
        end

        Copy: begin
          // Issue the next read: upper row forwards, right side forwards, lower row and left
          // side backwards; then take last cycle's.
          logic [CA:0] length;
          logic        more;
          length = copy_chain_q == 2'd0 ? n_upper_q : copy_chain_q == 2'd1 ? n_right_q :
                   copy_chain_q == 2'd2 ? n_lower_q : n_left_q;
          more = 1'b0;
          if (copy_chain_q[1] == 1'b0 && copy_at_q < length) begin
            read_valid_q <= 1'b1;
            read_chain_q <= copy_chain_q;
            copy_at_q    <= copy_at_q + 1;
            more = 1'b1;
          end else if (copy_chain_q[1] == 1'b1 && copy_at_q != '0) begin
            read_valid_q <= 1'b1;
            read_chain_q <= copy_chain_q;
            copy_at_q    <= copy_at_q - 1;
            more = 1'b1;
          end
          if (!more) begin
            if (copy_chain_q == 2'd3) begin
              state_q <= CopyLast;
            end else begin
              copy_chain_q <= copy_chain_q + 1;
              // Reversed chains start at their end.
              copy_at_q <= copy_chain_q + 1 == 2'd2 ? n_lower_q :
                           copy_chain_q + 1 == 2'd3 ? n_left_q : '0;
            end
          end
          if (read_valid_q) begin
            if (has_pending_q && joined(same, pending_q.vertex, copied.vertex)) begin
              pending_q.lines <= pending_q.lines | copied.lines;
            end else begin
              pending_q     <= copied;
              has_pending_q <= 1'b1;
            end
          end
        end

        CopyLast: begin
          // The last read's entry, then the pending one: dropped into the first when they are
          // joined vertices.
          // (Copy issues no read in its last cycle: none is in flight.)
          if (closes_on_first) lines_0_q <= lines_0_q | pending_q.lines;
          has_pending_q <= 1'b0;
          state_q       <= Corners3;
        end

        Corners3: begin
          if (n_poly_q >= 3) begin
            for (int k = 0; k < Corners; k++) corner_q[k] <= corners_all[k];
            n_corners_q <= n_all > 5'(Corners) ? 4'(Corners) : 4'(n_all);
            if (corners_over_q || n_all > 5'(Corners)) overflow_q <= 1'b1;
          end
          state_q <= Steps;
        end

        default: state_q <= Steps;
      endcase
      if (poly_we) begin
        poly_q[n_poly_q[PA-1:0]] <= pending_q[PolyBits-1:0];
        n_poly_q      <= n_poly_q + 1;
        lines_back2_q <= lines_back1_q;
        lines_back1_q <= pending_q.lines;
        if (n_poly_q == '0) begin
          first_vertex_q <= pending_q.vertex;
          lines_0_q      <= pending_q.lines;
        end
        if (n_poly_q == 1) lines_1_q <= pending_q.lines;
        if (n_poly_q == 2) lines_2_q <= pending_q.lines;
        // Point n - 1 has both its neighbours now (from point 2 on, the copy's corners).
        if (n_poly_q >= 3 && (lines_back2_q & lines_back1_q & pending_q.lines) == '0) begin
          if (n_corners_q == 4'(Corners)) corners_over_q <= 1'b1;
          else begin
            corner_q[n_corners_q[2:0]] <= PA'(n_poly_q - (PA + 1)'(1));
            n_corners_q <= n_corners_q + 1;
          end
        end
      end
      // The region's lower row becomes the next one's upper row, and its sides empty.
      if (state_q == Corners3) begin
        upper_half_q <= !upper_half_q;
        n_upper_q    <= n_lower_q;
        n_right_q    <= '0;
        n_lower_q    <= '0;
        n_left_q     <= '0;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      walk_q <= WalkIdle;
    end else begin
      unique case (walk_q)
        WalkIdle: begin
          if (walk_start) begin
            walk_q      <= Select;
            walk_flip_q <= flip_q;
            pair_a_q    <= 3'd0;
            pair_b_q    <= 3'd1;
            best_q      <= '0;
          end
        end

        Select: begin
          if (n_corners_q < 2) begin
            s_q <= '0;
            e_q <= PA'(n_poly_q >> 1);
            walk_q <= WalkRead;
            walk_read_q <= 3'd0;
          end else begin
            logic [PA:0] between, fewer;
            between = (PA + 1)'(corner_q[pair_b_q]) - (PA + 1)'(corner_q[pair_a_q]) - 1;
            fewer = between < n_poly_q - 2 - between ? between : n_poly_q - 2 - between;
            if (pair_a_q == 0 && pair_b_q == 1) begin
              s_q <= corner_q[0];
              e_q <= corner_q[1];
            end
            if (fewer > best_q) begin
              best_q <= fewer;
              s_q    <= corner_q[pair_a_q];
              e_q    <= corner_q[pair_b_q];
            end
            if (4'(pair_b_q) + 1 < n_corners_q) begin
              pair_b_q <= pair_b_q + 1;
            end else if (4'(pair_a_q) + 2 < n_corners_q) begin
              pair_a_q <= pair_a_q + 1;
              pair_b_q <= pair_a_q + 2;
            end else begin
              walk_q      <= WalkRead;
              walk_read_q <= 3'd0;
            end
          end
        end

        WalkRead: begin
          // Reads S, E, upper(1) and lower(1), one a cycle.
          walk_read_q <= walk_read_q + 1;
          unique case (walk_read_q)
            3'd1: begin
              cur_u_q <= poly_rd_q;
              cur_l_q <= poly_rd_q.number;
            end
            3'd2: rightwards_q <= !(poly_rd_q.x < cur_u_q.x);
            3'd3: next_u_q <= poly_rd_q;
            3'd4: begin
              next_l_q <= poly_rd_q;
              i_q      <= '0;
              k_q      <= '0;
              nu_q     <= (PA + 1)'(e_q) - (PA + 1)'(s_q) + 1;
              nl_q     <= n_poly_q - ((PA + 1)'(e_q) - (PA + 1)'(s_q)) + 1;
              walk_fresh_q <= 1'b0;
              walk_q   <= WalkStep;
            end
            default: ;
          endcase
        end

        WalkStep: begin
          // A triangle a cycle; the read issued for the side that steps is its next point.
          next_u_q     <= next_u;
          next_l_q     <= next_l;
          walk_fresh_q <= 1'b0;
          if (!(i_q + 1 < nu_q || k_q + 1 < nl_q)) begin
            walk_q  <= WalkIdle;
          end else if (tri_in_ready) begin
            walk_upper_q <= upper_step;
            walk_fresh_q <= 1'b1;
            if (upper_step) begin
              cur_u_q <= next_u;
              i_q     <= i_q + 1;
            end else begin
              cur_l_q <= next_l.number;
              k_q     <= k_q + 1;
            end
          end
        end

        default: walk_q <= WalkIdle;
      endcase
    end
  end

  assign tri_push = walk_q == WalkStep && (i_q + 1 < nu_q || k_q + 1 < nl_q) && tri_in_ready;

endmodule

`default_nettype wire
