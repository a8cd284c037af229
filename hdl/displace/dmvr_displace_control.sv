// dmvr_displace_control: the scan displacement unit's set-up and control: per screen triangle
// the vertices sorted and set up, then region by region the jobs of its points for
// dmvr_displace_point (from two edge walkers, the long side and the short one, and the span
// between a row's ends) and the steps that tell dmvr_displace_emitter where each point goes.
//   Latency   : a triangle in -> its first job 2 cycles; a job per cycle while the walkers have
//               crossings; per row a wait for its ends' samples (dmvr_displace_point's latency)
//   Interfaces: tri_* screen triangles (valid/ready), job_* jobs (valid/ready), step_* steps
//               (valid/ready), row_* a row end's sample from dmvr_displace_point (a pulse),
//               frame registers, counters
//   Model     : cpp_model/include/dmvr/scan_control.h  dmvr::ScanControl::scan() over
//               cpp_model/src/fixed/scan_displace.cpp FixedDatapath   (bit-exact, through
//               dmvr_displace_scan's test)
//   Test      : tests/unit/displace/test_dmvr_displace_scan.cpp
// Purpose: docs/interfaces.md §12.6, with SB = SCREEN_BITS, UB = UNIT_BITS, HB = HOMOG_BITS,
//   S = SAMPLE_BITS.
//   tri_data_i, LSB first: three vertices, each sx[SB], sy[SB], z[UB], q[UB], u[UB], v[UB],
//   H of Q [4 x HB] (dmvr::FixedScanVertex), counter-clockwise as the base triangle.
//   job_data_o: dmvr_displace_point's in_data_i with TagBits = 2: bit 0 marks the lower row's
//   left end, bit 1 its right end, whose samples come back on row_* as they leave the unit.
//   step_data_o: a dmvr_displace_pkg::displace_step_t.
//   Order (ScanControl::scan): a triangle with two vertices the same sample is dropped
//   (degenerate_o counts it); else the vertices T, M, B go first, then per region the right
//   side's points between its rows, the left side's, the lower row's left and right ends, then
//   (their samples back from the point unit) the span between them from left to right.
//   error_o (sticky until reset): the two sides crossed different rows, which the model rules
//   out; the triangle is ended there.
`default_nettype none

module dmvr_displace_control #(
  parameter  int unsigned StepDepth  = 64,  // steps ahead of the emitter: its points in flight
  // Derived, do not override: the stream widths.
  localparam int unsigned SB         = dmvr_displace_pkg::SCREEN_BITS,
  localparam int unsigned UB         = dmvr_displace_pkg::UNIT_BITS,
  localparam int unsigned HB         = dmvr_displace_pkg::HOMOG_BITS,
  localparam int unsigned S          = dmvr_displace_pkg::SAMPLE_BITS,
  localparam int unsigned SideBits   = $clog2(dmvr_displace_pkg::MAX_IMAGE_SIDE + 1),
  localparam int unsigned VertexBits = 2 * SB + 4 * UB + 4 * HB,
  localparam int unsigned ON         = 2 * SB + 1,
  localparam int unsigned JobBits    = 5 * SB + ON + 3 + 2 * S + 2,
  localparam int unsigned StepBits   = dmvr_displace_pkg::STEP_BITS
) (
  input  logic                    clk_i,
  input  logic                    rst_i,

  input  logic                    perspective_i,
  input  logic                    wrap_u_i,
  input  logic [SideBits-1:0]     width_i,
  input  logic [SideBits-1:0]     height_i,

  input  logic                    tri_valid_i,
  output logic                    tri_ready_o,
  input  logic [3*VertexBits-1:0] tri_data_i,

  output logic                    job_valid_o,
  input  logic                    job_ready_i,
  output logic [JobBits-1:0]      job_data_o,

  output logic                    step_valid_o,
  input  logic                    step_ready_i,
  output logic [StepBits-1:0]     step_data_o,

  input  logic                    row_valid_i,
  input  logic                    row_right_i,
  input  logic [S-1:0]            row_sample_i,

  output logic                    idle_o,
  output logic                    error_o,
  output logic [31:0]             scanned_o,
  output logic [31:0]             degenerate_o,
  output logic [31:0]             rows_o
);

  localparam int unsigned UF = dmvr_displace_pkg::UNIT_FRAC_BITS;
  localparam int unsigned PF = dmvr_displace_pkg::SCREEN_FRAC_BITS;
  localparam int unsigned TB = dmvr_displace_pkg::TEX_COORD_BITS;
  localparam int unsigned I  = SideBits - 1;
  localparam int unsigned CW = SB - PF + 2;  // a pixel index before clamping, signed
  localparam int unsigned WalkBits = 5 * SB + ON + 1 + I + 2;

  // ---- set-up: samples, the order T, M, B, the orientation ----
  // A vertex as a sample: u·q and v·q from u, v and q (or u and v themselves). (Yosys 0.23
  // cannot assign a struct result's fields: the whole, in the struct's order.)
  function automatic dmvr_displace_pkg::displace_sample_t setup(
      input logic [VertexBits-1:0] vertex, input logic perspective);
    logic signed [SB-1:0] sx, sy;
    logic signed [UB-1:0] z, q, u, v;
    logic [4*HB-1:0]      maximal;
    logic signed [TB-1:0] uq, vq;
    {maximal, v, u, q, z, sy, sx} = vertex;
    uq = perspective ? TB'(dmvr_displace_pkg::mul_rnd(64'(u), 64'(q), UF)) : TB'(u);
    vq = perspective ? TB'(dmvr_displace_pkg::mul_rnd(64'(v), 64'(q), UF)) : TB'(v);
    setup = {TB'(v), TB'(u), maximal[3 * HB +: HB], maximal[2 * HB +: HB], maximal[HB +: HB],
             maximal[0 +: HB], vq, uq, q, z, sy, sx};
  endfunction

  // (Yosys 0.23 reads no unpacked arrays of structs: three signals.)
  dmvr_displace_pkg::displace_sample_t v0_d, v1_d, v2_d, t_d, m_d, b_d;
  assign v0_d = setup(tri_data_i[0 +: VertexBits], perspective_i);
  assign v1_d = setup(tri_data_i[VertexBits +: VertexBits], perspective_i);
  assign v2_d = setup(tri_data_i[2 * VertexBits +: VertexBits], perspective_i);

  // Before in the scan order: (sy, sx, index).
  function automatic logic scan_before(input logic signed [SB-1:0] a_sy, a_sx, b_sy, b_sx);
    scan_before = a_sy < b_sy || (a_sy == b_sy && a_sx <= b_sx);  // equal: by index
  endfunction

  logic [1:0] order_t, order_m, order_b;
  logic       even, m_right, degenerate;
  logic signed [2*SB+2:0] cross_product;
  logic signed [SB:0]     bx, by, mx, my;  // B and M relative to T
  always_comb begin
    logic c01, c02, c12;
    c01 = scan_before(v0_d.sy, v0_d.sx, v1_d.sy, v1_d.sx);
    c02 = scan_before(v0_d.sy, v0_d.sx, v2_d.sy, v2_d.sx);
    c12 = scan_before(v1_d.sy, v1_d.sx, v2_d.sy, v2_d.sx);
    if (c01 && c12) {order_t, order_m, order_b} = {2'd0, 2'd1, 2'd2};
    else if (c01 && c02) {order_t, order_m, order_b} = {2'd0, 2'd2, 2'd1};
    else if (c01) {order_t, order_m, order_b} = {2'd2, 2'd0, 2'd1};
    else if (c02) {order_t, order_m, order_b} = {2'd1, 2'd0, 2'd2};
    else if (c12) {order_t, order_m, order_b} = {2'd1, 2'd2, 2'd0};
    else {order_t, order_m, order_b} = {2'd2, 2'd1, 2'd0};
    even = (order_t == 2'd0 && order_m == 2'd1) || (order_t == 2'd1 && order_m == 2'd2) ||
           (order_t == 2'd2 && order_m == 2'd0);
    t_d = order_t == 2'd0 ? v0_d : order_t == 2'd1 ? v1_d : v2_d;
    m_d = order_m == 2'd0 ? v0_d : order_m == 2'd1 ? v1_d : v2_d;
    b_d = order_b == 2'd0 ? v0_d : order_b == 2'd1 ? v1_d : v2_d;
    bx = (SB + 1)'(b_d.sx) - (SB + 1)'(t_d.sx);
    by = (SB + 1)'(b_d.sy) - (SB + 1)'(t_d.sy);
    mx = (SB + 1)'(m_d.sx) - (SB + 1)'(t_d.sx);
    my = (SB + 1)'(m_d.sy) - (SB + 1)'(t_d.sy);
    cross_product = (2 * SB + 3)'(bx) * (2 * SB + 3)'(my) - (2 * SB + 3)'(by) * (2 * SB + 3)'(mx);
    m_right = cross_product <= 0;  // collinear: the right by choice
    degenerate = v0_d == v1_d || v1_d == v2_d || v0_d == v2_d;
  end

  // ---- the walkers: the long side T-B, the short side T-M then M-B ----
  logic                long_load_valid, long_load_ready, short_load_valid, short_load_ready;
  logic [2*S-1:0]      long_load, short_load;
  logic [S-1:0]        long_a, long_b, short_a, short_b;
  logic                long_valid, long_ready, short_valid, short_ready;
  logic [WalkBits-1:0] long_beat, short_beat;

  dmvr_displace_edge_walker u_long (
    .clk_i        (clk_i),
    .rst_i        (rst_i),
    .perspective_i(perspective_i),
    .wrap_u_i     (wrap_u_i),
    .width_i      (width_i),
    .height_i     (height_i),
    .load_valid_i (long_load_valid),
    .load_ready_o (long_load_ready),
    .load_data_i  (long_load),
    .a_o          (long_a),
    .b_o          (long_b),
    .out_valid_o  (long_valid),
    .out_ready_i  (long_ready),
    .out_data_o   (long_beat)
  );

  dmvr_displace_edge_walker u_short (
    .clk_i        (clk_i),
    .rst_i        (rst_i),
    .perspective_i(perspective_i),
    .wrap_u_i     (wrap_u_i),
    .width_i      (width_i),
    .height_i     (height_i),
    .load_valid_i (short_load_valid),
    .load_ready_o (short_load_ready),
    .load_data_i  (short_load),
    .a_o          (short_a),
    .b_o          (short_b),
    .out_valid_o  (short_valid),
    .out_ready_i  (short_ready),
    .out_data_o   (short_beat)
  );

  // ---- state ----
  typedef enum logic [3:0] {
    Idle,
    Vertices,
    Load,
    Side,      // the right side, then the left, up to their row points or ends
    RowLeft,
    RowRight,
    WaitRow,
    SpanSetup,
    Span,
    RegionEnd,
    LastB,
    LastRegion,
    LastTriangle
  } state_e;
  state_e state_q;

  dmvr_displace_pkg::displace_sample_t t_q, m_q, b_q;
  logic       flip_q, m_right_q, m_on_row_q;
  logic [I-1:0] m_row_q;
  logic [1:0] vertex_k_q;
  logic       side_left_q;       // Side: working on the left side (else the right)
  // The short side's phase: its walker on T-M, M itself next, its walker to load with M-B,
  // its walker on M-B.
  typedef enum logic [1:0] {
    OnTM,
    AtM,
    LoadMB,
    OnMB
  } phase_e;
  phase_e     phase_q;
  logic       right_done_q, right_at_m_q, left_at_m_q;
  logic [4:0] row_line_q;
  logic [I-1:0] row_q;
  dmvr_displace_pkg::displace_sample_t row_l_q, row_r_q;
  logic       have_l_q, have_r_q;
  logic signed [CW-1:0] span_i_q, span_last_q;
  logic       span_first_q;
  // The context of the last job: a new one makes the next job `first`.
  typedef enum logic [1:0] {
    FromNone,
    FromLong,
    FromShort,
    FromSpan
  } source_e;
  source_e    source_q;
  logic       error_q;
  logic [31:0] scanned_q, degenerate_q, rows_q;
  assign error_o      = error_q;
  assign scanned_o    = scanned_q;
  assign degenerate_o = degenerate_q;
  assign rows_o       = rows_q;

  // ---- the walkers' beats ----
  // A job's fields (dmvr_displace_point's layout), and a walker's beat: them and the crossing.
  typedef struct packed {
    logic                 on_y;
    logic [SB-1:0]        offset_den;
    logic signed [ON-1:0] offset_num;
    logic signed [SB-1:0] y;
    logic signed [SB-1:0] x;
    logic [SB-1:0]        t_den;
    logic [SB-1:0]        t_num;
  } fields_t;
  typedef struct packed {
    logic         end_of_edge;
    logic         column;
    logic [I-1:0] index;
    fields_t      f;
  } walk_t;
  walk_t long_w, short_w;
  assign long_w  = long_beat;
  assign short_w = short_beat;

  // The side being worked on: which walker (the long one, or the short one in its phase).
  logic side_is_long;
  assign side_is_long = side_left_q ? m_right_q : !m_right_q;

  // ---- outputs: the job register, the step FIFO ----
  logic                     job_valid_q;
  logic [JobBits-1:0]       job_q;
  logic                     step_in_ready;
  logic                     issue_ok;  // a job and a step can go this cycle
  assign job_valid_o = job_valid_q;
  assign job_data_o  = job_q;
  assign issue_ok    = (!job_valid_q || job_ready_i) && step_in_ready;

  logic                     step_push;
  dmvr_displace_pkg::displace_step_t step_d;
  logic [$clog2(StepDepth + 1)-1:0] step_level;
  dmvr_fifo_sync #(
    .Width(StepBits),
    .Depth(StepDepth)
  ) u_steps (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (step_push),
    .in_ready_o (step_in_ready),
    .in_data_i  (step_d),
    .out_valid_o(step_valid_o),
    .out_ready_i(step_ready_i),
    .out_data_o (step_data_o),
    .level_o    (step_level)
  );

  assign idle_o = state_q == Idle && !job_valid_q && step_level == '0 && !tri_valid_i;

  // A job of the point unit, dmvr_displace_point's layout, tag 0.


  // dmvr_displace_pkg's pixel functions at this unit's widths.
  function automatic logic signed [CW-1:0] first_above(input logic signed [SB-1:0] lo_v);
    first_above = CW'(dmvr_displace_pkg::displace_first_centre_above(64'(lo_v)));
  endfunction
  function automatic logic signed [CW-1:0] last_below(input logic signed [SB-1:0] hi_v,
                                                     input logic [SideBits-1:0] side);
    last_below = CW'(dmvr_displace_pkg::displace_last_centre_below(64'(hi_v), 64'(side)));
  endfunction
  function automatic logic signed [SB-1:0] centre(input logic signed [CW-1:0] i);
    centre = SB'(dmvr_displace_pkg::displace_centre(64'(i)));
  endfunction

  // A walker's next job is `first` when the last job was another's or it was loaded since.
  logic fresh_long_q, fresh_short_q;
  logic first_long, first_short;
  assign first_long  = source_q != FromLong || fresh_long_q;
  assign first_short = source_q != FromShort || fresh_short_q;

  // ---- what the side state does this cycle ----
  // The side's beat: a walker's, or M (no beat), or nothing yet.
  walk_t      side_w;
  logic       side_beat, side_is_m, side_load_mb;
  logic [2:0] side_role;
  logic [4:0] side_line;
  logic [S-1:0] side_a, side_b;
  always_comb begin
    side_beat    = 1'b0;
    side_is_m    = 1'b0;
    side_load_mb = 1'b0;
    side_w       = long_w;
    side_role    = dmvr_displace_pkg::ROLE_EDGE_TB;
    side_line    = dmvr_displace_pkg::LINE_TB;
    side_a       = long_a;
    side_b       = long_b;
    if (side_is_long) begin
      side_beat = long_valid;
    end else begin
      side_w = short_w;
      side_a = short_a;
      side_b = short_b;
      side_role = phase_q == OnMB ? dmvr_displace_pkg::ROLE_EDGE_MB :
                  dmvr_displace_pkg::ROLE_EDGE_TM;
      side_line = phase_q == OnMB ? dmvr_displace_pkg::LINE_MB : dmvr_displace_pkg::LINE_TM;
      side_beat    = (phase_q == OnTM || phase_q == OnMB) && short_valid;
      side_is_m    = phase_q == AtM;
      side_load_mb = phase_q == LoadMB;
    end
  end

  // The ends of the row: the row beat of each side's walker, or M.
  logic [S-1:0] l_a, l_b, r_a, r_b;
  fields_t      l_f, r_f;
  logic [2:0]   l_role, r_role;
  logic [4:0]   l_line, r_line;
  always_comb begin
    // The left side is the long one when M is on the right.
    l_f    = m_right_q ? long_w.f : short_w.f;
    l_a    = m_right_q ? long_a : short_a;
    l_b    = m_right_q ? long_b : short_b;
    r_f    = m_right_q ? short_w.f : long_w.f;
    r_a    = m_right_q ? short_a : long_a;
    r_b    = m_right_q ? short_b : long_b;
    l_role = m_right_q ? dmvr_displace_pkg::ROLE_EDGE_TB :
             phase_q == OnMB ? dmvr_displace_pkg::ROLE_EDGE_MB : dmvr_displace_pkg::ROLE_EDGE_TM;
    r_role = !m_right_q ? dmvr_displace_pkg::ROLE_EDGE_TB :
             phase_q == OnMB ? dmvr_displace_pkg::ROLE_EDGE_MB : dmvr_displace_pkg::ROLE_EDGE_TM;
    l_line = m_right_q ? dmvr_displace_pkg::LINE_TB :
             phase_q == OnMB ? dmvr_displace_pkg::LINE_MB : dmvr_displace_pkg::LINE_TM;
    r_line = !m_right_q ? dmvr_displace_pkg::LINE_TB :
             phase_q == OnMB ? dmvr_displace_pkg::LINE_MB : dmvr_displace_pkg::LINE_TM;
  end

  // The span's right end, unwrapped towards the left's.
  dmvr_displace_pkg::displace_sample_t span_r;
  always_comb begin
    logic signed [1:0] step;
    logic signed [TB-1:0] period;
    step = wrap_u_i ? 2'(dmvr_displace_pkg::displace_unwrap_step(64'(row_l_q.u), 64'(row_r_q.u)))
                    : 2'sd0;
    period = perspective_i ? TB'(row_r_q.q) : TB'(1 << UF);
    span_r = row_r_q;
    if (step > 0) begin
      span_r.u  = row_r_q.u + TB'(1 << UF);
      span_r.uq = row_r_q.uq + period;
    end else if (step < 0) begin
      span_r.u  = row_r_q.u - TB'(1 << UF);
      span_r.uq = row_r_q.uq - period;
    end
  end

  fields_t span_f;
  always_comb begin
    span_f            = '0;
    span_f.t_num      = SB'(centre(span_i_q) - row_l_q.sx);
    span_f.t_den      = SB'(row_r_q.sx - row_l_q.sx);
    span_f.x          = centre(span_i_q);
    span_f.y          = centre(CW'(row_q));
    span_f.offset_den = SB'(1);
  end

  // The jobs and steps of this cycle. (Yosys 0.23 infers latches for the arguments of a
  // function called in some branches of a process: the fields are set instead.)
  logic job_push, job_vertex, job_first;
  logic [1:0] job_tag;
  fields_t job_fields;
  dmvr_displace_pkg::displace_sample_t job_a, job_b;
  logic [JobBits-1:0] job_d;
  // dmvr_displace_point's layout.
  assign job_d = {job_tag, job_b, job_a, job_first, job_vertex, job_fields};
  logic long_take, short_take;
  // A vertex's job (Yosys 0.23 reads no struct variables local to a block: these are the
  // module's).
  dmvr_displace_pkg::displace_sample_t vertex_sample;
  fields_t vertex_fields;
  always_comb begin
    vertex_sample = vertex_k_q == 2'd0 ? t_q : vertex_k_q == 2'd1 ? m_q : b_q;
    vertex_fields = '0;
    vertex_fields.x = vertex_sample.sx;
    vertex_fields.y = vertex_sample.sy;
    vertex_fields.t_den = SB'(1);
    vertex_fields.offset_den = SB'(1);
  end

  always_comb begin
    logic left, at_m, is_long;
    left = state_q == RowLeft;
    at_m = left ? left_at_m_q : right_at_m_q;
    is_long = left ? m_right_q : !m_right_q;
    job_push   = 1'b0;
    job_fields = vertex_fields;
    job_vertex = 1'b0;
    job_first  = 1'b0;
    job_tag    = 2'b00;
    job_a      = span_r;
    job_b      = span_r;
    step_push  = 1'b0;
    step_d     = '0;
    step_d.flip = flip_q;
    long_take  = 1'b0;
    short_take = 1'b0;
    tri_ready_o = 1'b0;
    long_load_valid  = 1'b0;
    short_load_valid = 1'b0;
    long_load  = {b_q, t_q};
    short_load = state_q == Load ? {m_q, t_q} : {b_q, m_q};  // T-M first, then M-B
    unique case (state_q)
      Idle: tri_ready_o = 1'b1;
      Vertices: begin
        if (issue_ok) begin
          job_push   = 1'b1;
          job_fields = vertex_fields;
          job_vertex = 1'b1;
          job_first = 1'b1;
          job_a = vertex_sample;
          job_b = vertex_sample;
          step_push = 1'b1;
          step_d.kind = dmvr_displace_pkg::STEP_POINT;
          step_d.place = dmvr_displace_pkg::PLACE_VERTEX;
          step_d.role = {1'b0, vertex_k_q};
        end
      end
      Load: begin
        long_load_valid  = 1'b1;
        short_load_valid = 1'b1;
      end
      Side: begin
        if (side_load_mb) begin
          short_load_valid = 1'b1;
        end else if (side_is_m && !m_on_row_q) begin
          // M between the rows: a vertex of this side.
          step_push = step_in_ready;
          step_d.kind = dmvr_displace_pkg::STEP_VERTEX;
          step_d.place = side_left_q ? dmvr_displace_pkg::PLACE_LEFT :
                                       dmvr_displace_pkg::PLACE_RIGHT;
          step_d.lines = dmvr_displace_pkg::LINE_TM | dmvr_displace_pkg::LINE_MB;
          step_d.vertex = 2'd1;
        end else if (side_beat && !side_w.end_of_edge && side_w.column && issue_ok) begin
          job_push   = 1'b1;
          job_fields = side_w.f;
          job_first = side_is_long ? first_long : first_short;
          job_a = side_a;
          job_b = side_b;
          step_push = 1'b1;
          step_d.kind = dmvr_displace_pkg::STEP_POINT;
          step_d.place = side_left_q ? dmvr_displace_pkg::PLACE_LEFT :
                                       dmvr_displace_pkg::PLACE_RIGHT;
          step_d.role = side_role;
          step_d.crossing = -$signed({2'b0, side_w.index}) - 1;
          step_d.lines = side_line;
          long_take  = side_is_long;
          short_take = !side_is_long;
        end else if (side_beat && side_w.end_of_edge) begin
          long_take  = side_is_long;
          short_take = !side_is_long;
        end
      end
      RowLeft, RowRight: begin
        if (at_m) begin
          step_push = step_in_ready;
          step_d.kind = dmvr_displace_pkg::STEP_VERTEX;
          step_d.place = left ? dmvr_displace_pkg::PLACE_LOW_L :
                                dmvr_displace_pkg::PLACE_LOW_R;
          step_d.lines = dmvr_displace_pkg::LINE_TM | dmvr_displace_pkg::LINE_MB | row_line_q;
          step_d.vertex = 2'd1;
        end else if (issue_ok) begin
          job_push   = 1'b1;
          job_fields = left ? l_f : r_f;
          job_first = is_long ? first_long : first_short;
          job_tag = left ? 2'b01 : 2'b10;
          job_a = left ? l_a : r_a;
          job_b = left ? l_b : r_b;
          step_push = 1'b1;
          step_d.kind = dmvr_displace_pkg::STEP_POINT;
          step_d.place = left ? dmvr_displace_pkg::PLACE_LOW_L :
                                dmvr_displace_pkg::PLACE_LOW_R;
          step_d.role = left ? l_role : r_role;
          step_d.crossing = $signed({2'b0, row_q});
          step_d.lines = (left ? l_line : r_line) | row_line_q;
          long_take  = is_long;
          short_take = !is_long;
        end
      end
      Span: begin
        if (span_i_q <= span_last_q && issue_ok) begin
          job_push   = 1'b1;
          job_fields = span_f;
          job_first = span_first_q;
          job_a = row_l_q;
          job_b = span_r;
          step_push = 1'b1;
          step_d.kind = dmvr_displace_pkg::STEP_POINT;
          step_d.place = dmvr_displace_pkg::PLACE_SPAN;
          step_d.role = dmvr_displace_pkg::ROLE_SPAN;
          step_d.lines = row_line_q;
        end
      end
      RegionEnd, LastRegion, LastTriangle: begin
        step_push = step_in_ready;
        step_d.kind = state_q == LastTriangle ? dmvr_displace_pkg::STEP_TRIANGLE :
                                                dmvr_displace_pkg::STEP_REGION;
      end
      LastB: begin
        step_push = step_in_ready;
        step_d.kind = dmvr_displace_pkg::STEP_VERTEX;
        step_d.place = dmvr_displace_pkg::PLACE_LOW_L;
        step_d.lines = dmvr_displace_pkg::LINE_TB | dmvr_displace_pkg::LINE_MB;
        step_d.vertex = 2'd2;
      end
      default: ;
    endcase
  end
  assign long_ready  = long_take;
  assign short_ready = short_take;

  // ---- the sequence ----
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      state_q      <= Idle;
      job_valid_q  <= 1'b0;
      error_q      <= 1'b0;
      scanned_q    <= '0;
      degenerate_q <= '0;
      rows_q       <= '0;
      source_q     <= FromNone;
      have_l_q     <= 1'b0;
      have_r_q     <= 1'b0;
    end else begin
      if (job_valid_q && job_ready_i) job_valid_q <= 1'b0;
      if (job_push) begin
        job_valid_q <= 1'b1;
        job_q       <= job_d;
      end
      if (row_valid_i) begin
        if (row_right_i) begin
          row_r_q  <= row_sample_i;
          have_r_q <= 1'b1;
        end else begin
          row_l_q  <= row_sample_i;
          have_l_q <= 1'b1;
        end
      end
      unique case (state_q)
        Idle: begin
          if (tri_valid_i) begin
            scanned_q <= scanned_q + 1;
            if (degenerate) begin
              degenerate_q <= degenerate_q + 1;
            end else begin
              t_q        <= t_d;
              m_q        <= m_d;
              b_q        <= b_d;
              m_right_q  <= m_right;
              flip_q     <= even != m_right;
              vertex_k_q <= 2'd0;
              state_q    <= Vertices;
            end
          end
        end
        Vertices: begin
          if (job_push) begin
            source_q   <= FromNone;
            vertex_k_q <= vertex_k_q + 1;
            if (vertex_k_q == 2'd2) state_q <= Load;
          end
        end
        Load: begin
          // M's row: strictly between T and B, on the image, on a row centre.
          m_on_row_q <= t_q.sy < m_q.sy && m_q.sy < b_q.sy && m_q.sy > 0 &&
                        m_q.sy < SB'($signed({1'b0, height_i, PF'(0)})) &&
                        m_q.sy[PF-1:0] == PF'(1 << (PF - 1));
          m_row_q <= I'(m_q.sy >>> PF);
          if (long_load_ready && short_load_ready) begin
            fresh_long_q  <= 1'b1;
            fresh_short_q <= 1'b1;
            phase_q       <= OnTM;
            side_left_q   <= 1'b0;
            right_done_q  <= 1'b0;
            right_at_m_q  <= 1'b0;
            left_at_m_q   <= 1'b0;
            state_q       <= Side;
          end
        end
        Side: begin
          logic stop, done, at_m;
          stop = 1'b0;
          done = 1'b0;
          at_m = 1'b0;
          if (side_load_mb) begin
            if (short_load_ready) begin
              phase_q       <= OnMB;
              fresh_short_q <= 1'b1;
            end
          end else if (side_is_m) begin
            if (m_on_row_q) begin
              stop = 1'b1;
              at_m = 1'b1;
            end else if (step_push) begin
              phase_q <= LoadMB;
            end
          end else if (side_beat) begin
            if (side_w.end_of_edge) begin
              if (side_is_long || phase_q == OnMB) begin
                stop = 1'b1;
                done = 1'b1;
              end else begin
                phase_q <= AtM;
              end
            end else if (!side_w.column) begin
              stop = 1'b1;  // the row point: the row's end on this side
            end else if (job_push) begin
              source_q <= side_is_long ? FromLong : FromShort;
              if (side_is_long) fresh_long_q <= 1'b0;
              else fresh_short_q <= 1'b0;
            end
          end
          if (stop) begin
            if (side_left_q) begin
              left_at_m_q <= at_m;
            end else begin
              right_done_q <= done;
              right_at_m_q <= at_m;
            end
            if (!side_left_q) begin
              side_left_q <= 1'b1;
            end else begin
              side_left_q <= 1'b0;
              if (right_done_q && done) begin
                state_q <= LastB;
              end else if (right_done_q || done) begin
                error_q <= 1'b1;
                state_q <= LastRegion;
              end else begin
                // The row: from the right side's row point (or M).
                logic [I-1:0] row;
                row = right_at_m_q ? m_row_q : (m_right_q ? short_w.index : long_w.index);
                row_q      <= row;
                row_line_q <= row[0] ? dmvr_displace_pkg::LINE_ODD_ROW :
                                       dmvr_displace_pkg::LINE_EVEN_ROW;
                rows_q     <= rows_q + 1;
                have_l_q   <= 1'b0;
                have_r_q   <= 1'b0;
                state_q    <= RowLeft;
              end
            end
          end
        end
        RowLeft, RowRight: begin
          logic left;
          left = state_q == RowLeft;
          if (step_push) begin
            if (left ? left_at_m_q : right_at_m_q) begin
              if (left) begin
                row_l_q  <= m_q;
                have_l_q <= 1'b1;
              end else begin
                row_r_q  <= m_q;
                have_r_q <= 1'b1;
              end
              phase_q <= LoadMB;  // past M
            end else begin
              logic is_long;
              is_long  = left ? m_right_q : !m_right_q;
              source_q <= is_long ? FromLong : FromShort;
              if (is_long) fresh_long_q <= 1'b0;
              else fresh_short_q <= 1'b0;
            end
            state_q <= left ? RowRight : WaitRow;
          end
        end
        WaitRow: begin
          if (have_l_q && have_r_q) state_q <= SpanSetup;
        end
        SpanSetup: begin
          span_i_q     <= first_above(row_l_q.sx) < CW'({1'b0, width_i}) ?
                          first_above(row_l_q.sx) : CW'({1'b0, width_i});
          span_last_q  <= last_below(row_r_q.sx, width_i);
          span_first_q <= 1'b1;
          state_q      <= Span;
        end
        Span: begin
          if (span_i_q > span_last_q) begin
            state_q <= RegionEnd;
          end else if (job_push) begin
            span_i_q     <= span_i_q + 1;
            span_first_q <= 1'b0;
            source_q     <= FromSpan;
          end
        end
        RegionEnd: begin
          if (step_push) begin
            state_q      <= Side;
            right_at_m_q <= 1'b0;
            left_at_m_q  <= 1'b0;
          end
        end
        LastB: if (step_push) state_q <= LastRegion;
        LastRegion: if (step_push) state_q <= LastTriangle;
        LastTriangle: if (step_push) state_q <= Idle;
        default: state_q <= Idle;
      endcase
    end
  end

`ifndef SYNTHESIS
  // The model rules it out (ScanControl::scan throws): the unit would hang at the next load.
  SidesCrossTheSameRows: assert property (@(posedge clk_i) disable iff (rst_i) !error_q);
  TriHold: assert property (@(posedge clk_i) disable iff (rst_i)
             tri_valid_i && !tri_ready_o |=> tri_valid_i && $stable(tri_data_i));
`endif

endmodule

`default_nettype wire
