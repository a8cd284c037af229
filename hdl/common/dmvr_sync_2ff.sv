// dmvr_sync_2ff: two-flop synchroniser bringing a signal into the clk_i domain.
//   Latency   : 2 clk_i edges (the value seen by the first flop at an edge appears after the next)
//   Interfaces: d_i asynchronous input, q_o synchronised output (no handshake)
//   Model     : cpp_model/include/dmvr/stream_models.h  dmvr::AsyncFifoModel (inside it)
//   Test      : tests/unit/test_dmvr_fifo_async.cpp (through dmvr_fifo_async)
// Purpose: only for signals where each bit may be sampled independently without harm: single
// bits, or multi-bit values of which at most one bit changes between samples (Gray pointers).
// ASYNC_REG keeps the two flops together in one slice and tells timing tools about them; a real
// flow still needs a max-delay constraint on the d_i path (fpga/ wrappers).
`default_nettype none

module dmvr_sync_2ff #(
  parameter int unsigned Width = 1,
  parameter logic [Width-1:0] ResetValue = '0
) (
  input  logic             clk_i,
  input  logic             rst_i,
  input  logic [Width-1:0] d_i,
  output logic [Width-1:0] q_o
);

  (* ASYNC_REG = "TRUE" *) logic [Width-1:0] meta_q;
  (* ASYNC_REG = "TRUE" *) logic [Width-1:0] sync_q;

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      meta_q <= ResetValue;
      sync_q <= ResetValue;
    end else begin
      meta_q <= d_i;
      sync_q <= meta_q;
    end
  end

  assign q_o = sync_q;

endmodule

`default_nettype wire
