// dmvr_displace_edge_walker: the scan displacement unit's edge walker: an edge's ends put in
// their canonical order and unwrapped, then its crossings with pixel rows and columns strictly
// between them, in order along the edge, one per cycle, each as a job of dmvr_displace_point.
//   Latency   : load -> first crossing 3 cycles; one crossing per cycle, a culled column
//               crossing costs a cycle; an `end` beat after the last
//   Interfaces: load_* an edge (valid/ready), out_* crossings (valid/ready), a_o / b_o the
//               ordered ends (the crossings' context, held until the next load), frame
//               registers
//   Model     : cpp_model/include/dmvr/fixed/scan_displace.h  dmvr::fixed_edge_ends(),
//               dmvr::fixed_edge_walk()   (bit-exact)
//   Test      : tests/unit/displace/test_dmvr_displace_edge_walker.cpp
// Purpose: docs/interfaces.md §12.5 (edge walker) and §12.6, with SB = SCREEN_BITS,
//   ON = 2·SB + 1, S = SAMPLE_BITS, I = IndexBits.
//   load_data_i, LSB first: the ends, samples a[S] and b[S] in either order.
//   out_data_o, LSB first: t_num[SB], t_den[SB], x[SB], y[SB], offset_num[ON], offset_den[SB],
//   offset_on_y (the job's fields, dmvr_displace_point's layout), index[I] (the row or column
//   crossed), column (index is a column), end (no crossing: the edge is done; the other fields
//   are don't care).
//   Frame registers (constant while an edge is walked): perspective_i, wrap_u_i, width_i and
//   height_i (the image, 1..MAX_IMAGE_SIDE).
// The walk: rows from the first centre below a.sy to the last above b.sy (within the image),
//   columns likewise between the ends' sx, in the direction of b; the next crossing is the row
//   when n·|dx| <= m·dy (n = row centre - a.sy, m = |column centre - a.sx|), exactly, and a
//   column crossing at the same place is skipped; a column crossing outside the image's height
//   is culled.
`default_nettype none

module dmvr_displace_edge_walker #(
  // Derived, do not override.
  localparam int unsigned SB       = dmvr_displace_pkg::SCREEN_BITS,
  localparam int unsigned S        = dmvr_displace_pkg::SAMPLE_BITS,
  localparam int unsigned ON       = 2 * SB + 1,
  localparam int unsigned SideBits = $clog2(dmvr_displace_pkg::MAX_IMAGE_SIDE + 1),
  localparam int unsigned I        = SideBits - 1,  // a row or column 0..MAX_IMAGE_SIDE - 1
  localparam int unsigned OutWidth = 5 * SB + ON + 1 + I + 2
) (
  input  logic                clk_i,
  input  logic                rst_i,

  input  logic                perspective_i,
  input  logic                wrap_u_i,
  input  logic [SideBits-1:0] width_i,
  input  logic [SideBits-1:0] height_i,

  input  logic                load_valid_i,
  output logic                load_ready_o,
  input  logic [2*S-1:0]      load_data_i,
  output logic [S-1:0]        a_o,
  output logic [S-1:0]        b_o,

  output logic                out_valid_o,
  input  logic                out_ready_i,
  output logic [OutWidth-1:0] out_data_o
);

  localparam int unsigned PF = dmvr_displace_pkg::SCREEN_FRAC_BITS;
  localparam int unsigned UF = dmvr_displace_pkg::UNIT_FRAC_BITS;
  localparam int unsigned TB = dmvr_displace_pkg::TEX_COORD_BITS;
  // One period of u.
  localparam logic signed [TB-1:0] UnitOne = 1 << UF;
  localparam int unsigned UB = dmvr_displace_pkg::UNIT_BITS;
  localparam int unsigned HB = dmvr_displace_pkg::HOMOG_BITS;
  localparam int unsigned CW = SB - PF + 2;  // a row or column index before clamping, signed
  localparam int unsigned PW = 2 * SB;       // n·|dx|, m·dy
  localparam int unsigned YW = 2 * SB + 2;   // a.sy·|dx| + m·dy, signed

  // ---- the ends: canonical order, then b's u unwrapped towards a's ----
  dmvr_displace_pkg::displace_sample_t in_a, in_b, lo, hi, hi_unwrapped;
  assign in_a = load_data_i[0 +: S];
  assign in_b = load_data_i[S +: S];

  // The canonical order: lexicographic on sy, sx, z, q, uq, vq, then H of Q, all signed; as one
  // unsigned number of those fields (a sample's low KeyBits, sx first), each field's sign bit
  // inverted.
  localparam int unsigned KeyBits = S - 2 * TB;
  localparam int unsigned AttrAt  = 2 * SB;  // z, q, uq, vq, mx, my, mz, mw from here
  function automatic logic [KeyBits-1:0] order_key(input logic [KeyBits-1:0] f);
    order_key = {~f[2 * SB - 1], f[SB +: SB - 1], ~f[SB - 1], f[0 +: SB - 1],
                 ~f[AttrAt + UB - 1], f[AttrAt +: UB - 1],
                 ~f[AttrAt + 2 * UB - 1], f[AttrAt + UB +: UB - 1],
                 ~f[AttrAt + 2 * UB + TB - 1], f[AttrAt + 2 * UB +: TB - 1],
                 ~f[AttrAt + 2 * UB + 2 * TB - 1], f[AttrAt + 2 * UB + TB +: TB - 1],
                 ~f[KeyBits - 3 * HB - 1], f[KeyBits - 4 * HB +: HB - 1],
                 ~f[KeyBits - 2 * HB - 1], f[KeyBits - 3 * HB +: HB - 1],
                 ~f[KeyBits - HB - 1], f[KeyBits - 2 * HB +: HB - 1],
                 ~f[KeyBits - 1], f[KeyBits - HB +: HB - 1]};
  endfunction
  // Continuous assignments: with these in one always_comb (lo and hi as block variables, the
  // unwrap as field writes), the xc7 netlist ran the unit test into its watchdog once in six
  // (idle10_stall90) while the RTL passed; the cause was not isolated.
  logic                 swap;
  logic signed [1:0]    unwrap_step;
  logic signed [TB-1:0] period, hi_u, hi_uq;
  assign swap = order_key(in_b[KeyBits-1:0]) < order_key(in_a[KeyBits-1:0]);
  assign lo   = swap ? in_b : in_a;
  assign hi   = swap ? in_a : in_b;
  assign unwrap_step = wrap_u_i ? 2'(dmvr_displace_pkg::displace_unwrap_step(64'(lo.u),
                                                                             64'(hi.u))) : 2'sd0;
  assign period = perspective_i ? TB'(hi.q) : UnitOne;
  assign hi_u   = unwrap_step > 0 ? hi.u + UnitOne : unwrap_step < 0 ? hi.u - UnitOne : hi.u;
  assign hi_uq  = unwrap_step > 0 ? hi.uq + period : unwrap_step < 0 ? hi.uq - period : hi.uq;
  assign hi_unwrapped = {hi.v, hi_u, hi.mw, hi.mz, hi.my, hi.mx, hi.vq, hi_uq, hi.q, hi.z, hi.sy,
                         hi.sx};

  // ---- state ----
  typedef enum logic [1:0] {
    Idle,
    Setup,
    Walk
  } state_e;
  state_e state_q;

  dmvr_displace_pkg::displace_sample_t a_q, b_q;
  assign a_o = a_q;
  assign b_o = b_q;

  logic signed [SB:0]     dx_q;
  logic [SB-1:0]          dy_q, adx_q;
  logic signed [CW-1:0]   row_q, last_row_q, column_q, last_column_q;
  logic                   step_down_q;  // columns run towards smaller x (dx < 0)
  logic signed [YW-1:0]   sy_adx_q;     // a.sy·|dx|
  logic [YW-2:0]          height_adx_q; // height·2^PF·|dx|

  assign load_ready_o = state_q == Idle;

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

  // ---- the next crossing ----
  logic                 rows_left, columns_left, row_next, on_centre, keep;
  logic [SB-1:0]        n, m;
  logic [PW-1:0]        n_adx, m_dy;
  logic signed [YW-1:0] y_adx;
  always_comb begin
    rows_left    = row_q <= last_row_q;
    columns_left = step_down_q ? column_q >= last_column_q : column_q <= last_column_q;
    n            = rows_left ? SB'(centre(row_q) - a_q.sy) : '0;
    m            = columns_left ? (step_down_q ? SB'(a_q.sx - centre(column_q)) :
                                   SB'(centre(column_q) - a_q.sx)) : '0;
    n_adx        = PW'(n) * PW'(adx_q);
    m_dy         = PW'(m) * PW'(dy_q);
    row_next     = rows_left && (!columns_left || n_adx <= m_dy);
    on_centre    = columns_left && n_adx == m_dy;
    y_adx        = sy_adx_q + YW'(m_dy);
    keep         = y_adx >= 0 && y_adx <= $signed({1'b0, height_adx_q});
  end

  // ---- the output register ----
  logic                out_valid_q;
  logic [OutWidth-1:0] out_q;
  logic                advance;  // the output register takes a beat or a cull this cycle
  assign out_valid_o = out_valid_q;
  assign out_data_o  = out_q;
  assign advance     = !out_valid_q || out_ready_i;

  logic [OutWidth-1:0] row_beat, column_beat, end_beat;
  logic signed [ON-1:0] n_dx;
  assign n_dx = dx_q < 0 ? -$signed({1'b0, n_adx}) : $signed({1'b0, n_adx});
  // {end, column, index, offset_on_y, offset_den, offset_num, y, x, t_den, t_num}
  assign row_beat    = {2'b00, I'(row_q), 1'b0, dy_q, ON'(n_dx), centre(row_q), a_q.sx, dy_q,
                        n};
  assign column_beat = {2'b01, I'(column_q), 1'b1, adx_q, ON'({1'b0, m_dy}), a_q.sy,
                        centre(column_q), adx_q, m};
  assign end_beat    = {1'b1, (OutWidth - 1)'(0)};

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      state_q     <= Idle;
      out_valid_q <= 1'b0;
    end else begin
      if (out_valid_q && out_ready_i) out_valid_q <= 1'b0;
      unique case (state_q)
        Idle: if (load_valid_i) state_q <= Setup;
        Setup: state_q <= Walk;
        Walk: begin
          if (advance) begin
            if (!rows_left && !columns_left) begin
              out_valid_q <= 1'b1;
              state_q     <= Idle;
            end else if (row_next || keep) begin
              out_valid_q <= 1'b1;
            end
          end
        end
        default: state_q <= Idle;
      endcase
    end
  end

  always_ff @(posedge clk_i) begin
    unique case (state_q)
      Idle: begin
        if (load_valid_i) begin
          a_q <= lo;
          b_q <= hi_unwrapped;
        end
      end
      Setup: begin
        logic signed [SB:0] dx, dy;
        logic [SB-1:0] adx;
        logic columns;
        dx  = (SB + 1)'(b_q.sx) - (SB + 1)'(a_q.sx);
        dy  = (SB + 1)'(b_q.sy) - (SB + 1)'(a_q.sy);
        adx = dx < 0 ? SB'(-dx) : SB'(dx);
        dx_q <= dx;
        dy_q <= SB'(dy);
        adx_q <= adx;
        sy_adx_q <= YW'(a_q.sy) * $signed({2'b0, adx});
        height_adx_q <= (YW - 1)'(height_i) * (YW - 1)'(adx) << PF;
        // Rows when the edge goes down, columns when it goes across and is not on a row.
        row_q <= CW'(1);
        last_row_q <= '0;
        if (dy > 0) begin
          row_q      <= first_above(a_q.sy);
          last_row_q <= last_below(b_q.sy, height_i);
        end
        columns = adx != '0 && !(dy == 0 && a_q.sy[PF-1:0] == PF'(1 << (PF - 1)));
        step_down_q <= 1'b0;
        column_q <= CW'(1);
        last_column_q <= '0;
        if (columns && dx < 0) begin
          step_down_q   <= 1'b1;
          column_q      <= last_below(a_q.sx, width_i);
          last_column_q <= first_above(b_q.sx);
        end else if (columns) begin
          column_q      <= first_above(a_q.sx);
          last_column_q <= last_below(b_q.sx, width_i);
        end
      end
      Walk: begin
        if (advance) begin
          if (!rows_left && !columns_left) begin
            out_q <= end_beat;
          end else if (row_next) begin
            out_q <= row_beat;
            row_q <= row_q + CW'(1);
            if (on_centre) column_q <= step_down_q ? column_q - CW'(1) : column_q + CW'(1);
          end else begin
            if (keep) out_q <= column_beat;
            column_q <= step_down_q ? column_q - CW'(1) : column_q + CW'(1);
          end
        end
      end
      default: ;
    endcase
  end

`ifndef SYNTHESIS
  // The ordered ends and the walk hold while crossings go out.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
