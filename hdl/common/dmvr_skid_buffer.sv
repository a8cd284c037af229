// dmvr_skid_buffer: valid/ready register slice that cuts every path (valid, data and ready).
//   Latency   : 1 cycle in -> out, one beat per cycle; holds up to 2 beats
//   Interfaces: in_* upstream stream (valid/ready), out_* downstream stream (valid/ready)
//   Model     : cpp_model/include/dmvr/stream_models.h  dmvr::SkidBufferModel  (cycle-exact)
//   Test      : tests/unit/test_dmvr_skid_buffer.cpp
// Purpose: the unit boundary. out_valid_o, out_data_o and in_ready_o all come straight from
// flops, so neither side sees a combinational path through this unit. When the sink stalls
// while a beat arrives (ready was already promised one cycle earlier), the beat parks in the
// skid register; in_ready_o drops only while the skid register is full. Behaviourally this is
// a 2-entry FIFO: out_valid_o = (beats held > 0), in_ready_o = (beats held < 2).
`default_nettype none

module dmvr_skid_buffer #(
  parameter int unsigned Width = 32
) (
  input  logic             clk_i,
  input  logic             rst_i,

  input  logic             in_valid_i,
  output logic             in_ready_o,
  input  logic [Width-1:0] in_data_i,

  output logic             out_valid_o,
  input  logic             out_ready_i,
  output logic [Width-1:0] out_data_o
);

  if (Width < 1) begin : g_bad_width
    $error("dmvr_skid_buffer: Width must be >= 1");
  end

  logic             out_valid_q, out_valid_d;
  logic             skid_valid_q, skid_valid_d;
  logic [Width-1:0] out_data_q, skid_data_q;
  logic             in_fire, out_free, load_out, load_out_from_skid, load_skid;

  assign in_ready_o  = ~skid_valid_q;
  assign out_valid_o = out_valid_q;
  assign out_data_o  = out_data_q;

  assign in_fire  = in_valid_i & in_ready_o;
  // The output register may take a new beat when it is empty or its beat leaves now.
  assign out_free = out_ready_i | ~out_valid_q;

  always_comb begin
    out_valid_d        = out_valid_q;
    skid_valid_d       = skid_valid_q;
    load_out           = 1'b0;
    load_out_from_skid = 1'b0;
    load_skid          = 1'b0;
    if (out_free) begin
      // The skid beat is older than anything on the input (in_ready_o is low while it waits).
      if (skid_valid_q) begin
        load_out           = 1'b1;
        load_out_from_skid = 1'b1;
        skid_valid_d       = 1'b0;
      end else begin
        load_out    = in_fire;
        out_valid_d = in_fire;
      end
    end else if (in_fire) begin
      load_skid    = 1'b1;
      skid_valid_d = 1'b1;
    end
  end

  // Valid flags are control state: reset them.
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      out_valid_q  <= 1'b0;
      skid_valid_q <= 1'b0;
    end else begin
      out_valid_q  <= out_valid_d;
      skid_valid_q <= skid_valid_d;
    end
  end

  // Data registers are not reset: they are only observed while their valid flag is set.
  always_ff @(posedge clk_i) begin
    if (load_out) begin
      out_data_q <= load_out_from_skid ? skid_data_q : in_data_i;
    end
    if (load_skid) begin
      skid_data_q <= in_data_i;
    end
  end

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
