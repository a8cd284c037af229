// dmvr_mip: maximum intensity projection's reduction on the `interp` stream.
//   Latency   : 1 cycle from a ray's ending beat in -> its beat out; one sample per cycle
//   Interfaces: in_* interpolated samples (valid/ready), out_* the same stream (valid/ready),
//               samples_o counter, mip_i frame register
//   Model     : cpp_model/src/fixed/pipeline.cpp  render_ray_fixed()'s MIP loop (the largest
//               dmvr::interpolate_density() of a ray), bit-exact
//   Test      : tests/unit/raycast/test_dmvr_mip.cpp
// Purpose: docs/interfaces.md §8.7 MIP and §8.8. in_data_i and out_data_o, LSB first:
//   density[D+W] (u(D+W).W), pass[PassWidth] (the gradient in the RPU), ctl[3 + RayBits]
//   (first, last, empty, ray).
//   mip_i = 0: every beat passes unchanged. mip_i = 1: a ray's beats are reduced to one beat,
//   sent with its `last` beat: density = the largest of the ray, pass = the last beat's,
//   ctl = first = last = 1 and the ray's `ray`; an empty beat passes unchanged. samples_o
//   counts the non-empty beats taken in MIP mode (every lattice sample, §8.8), wrapping.
//   Rays may interleave beat by beat (ray queueing, §8.10): the maximum is kept per slot, the
//   low log2(RaySlots) bits of `ray`; a slot's beats come in ray order.
// The running maximum is a one-cycle recurrence (a compare and a select); the output register
// is a dmvr_skid_buffer, so in_ready_o is its registered ready.
`default_nettype none

module dmvr_mip #(
  parameter  int unsigned PassWidth = 1,
  parameter  int unsigned RayBits   = 8,
  parameter  int unsigned RaySlots  = 1,   // rays interleaved: a power of 2, <= 2^RayBits
  parameter  int unsigned CountBits = 32,
  localparam int unsigned DW        = dmvr_fixed_pkg::DENSITY_BITS + dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned CtlWidth  = 3 + RayBits,
  localparam int unsigned Width     = DW + PassWidth + CtlWidth
) (
  input  logic                 clk_i,
  input  logic                 rst_i,

  input  logic                 mip_i,

  input  logic                 in_valid_i,
  output logic                 in_ready_o,
  input  logic [Width-1:0]     in_data_i,

  output logic                 out_valid_o,
  input  logic                 out_ready_i,
  output logic [Width-1:0]     out_data_o,

  output logic [CountBits-1:0] samples_o
);

  if (PassWidth < 1 || RayBits < 1 || CountBits < 1 || CountBits > 64) begin : g_bad_params
    $error("dmvr_mip: needs PassWidth >= 1, RayBits >= 1, CountBits 1..64");
  end
  if (RaySlots < 1 || (RaySlots & (RaySlots - 1)) != 0 || $clog2(RaySlots) > RayBits)
  begin : g_bad_ray_slots
    $error("dmvr_mip: RaySlots must be a power of 2 and at most 2^RayBits");
  end

  localparam int unsigned CtlLsb   = DW + PassWidth;
  localparam int unsigned FirstBit = CtlLsb;
  localparam int unsigned LastBit  = CtlLsb + 1;
  localparam int unsigned EmptyBit = CtlLsb + 2;
  localparam int unsigned RayLsb   = CtlLsb + 3;
  localparam int unsigned SlotBits = RaySlots > 1 ? $clog2(RaySlots) : 1;

  logic [DW-1:0]        largest_q [RaySlots];  // each slot's running maximum
  logic [DW-1:0]        density, largest;
  logic [SlotBits-1:0]  in_slot;
  logic                 in_fire, in_first, in_last, in_empty;
  logic                 out_valid;
  logic [Width-1:0]     out_data;
  logic [CountBits-1:0] samples_q;

  assign density  = in_data_i[0 +: DW];
  assign in_first = in_data_i[FirstBit];
  assign in_last  = in_data_i[LastBit];
  assign in_empty = in_data_i[EmptyBit];
  assign in_fire  = in_valid_i & in_ready_o;
  assign in_slot  = RaySlots > 1 ? in_data_i[RayLsb +: SlotBits] : '0;
  assign largest  = (in_first || density > largest_q[in_slot]) ? density : largest_q[in_slot];

  always_comb begin
    out_valid = in_valid_i;
    out_data  = in_data_i;
    if (mip_i && !in_empty) begin
      out_valid              = in_valid_i & in_last;
      out_data[0 +: DW]      = largest;
      out_data[FirstBit]     = 1'b1;
    end
  end

  always_ff @(posedge clk_i) begin
    if (in_fire) begin
      largest_q[in_slot] <= largest;
    end
  end

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      samples_q <= '0;
    end else if (in_fire && mip_i && !in_empty) begin
      samples_q <= samples_q + CountBits'(1);
    end
  end

  // A beat the reduction swallows (not the ray's last) is taken whenever the output could take
  // one, so in_ready_o stays a flop.
  dmvr_skid_buffer #(
    .Width(Width)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (out_valid),
    .in_ready_o (in_ready_o),
    .in_data_i  (out_data),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

  assign samples_o = samples_q;

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
