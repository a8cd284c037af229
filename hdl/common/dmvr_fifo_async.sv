// dmvr_fifo_async: dual-clock FIFO, Gray-coded pointers through two-flop synchronisers.
//   Latency   : in -> out 1 wr_clk_i edge (pointer register) + 2 rd_clk_i edges (synchroniser)
//               + 1 rd_clk_i edge (output register); one beat per edge of the slower clock
//   Interfaces: wr_clk_i domain: in_* write stream (valid/ready);
//               rd_clk_i domain: out_* read stream (valid/ready)
//   Model     : cpp_model/include/dmvr/stream_models.h  dmvr::AsyncFifoModel  (edge-exact)
//   Test      : tests/unit/test_dmvr_fifo_async.cpp
// Purpose: the clock-domain crossing (PCI 33 MHz <-> core 100 MHz). Holds up to Depth + 1 beats:
// Depth in the RAM and one in the read side's output register. Each side keeps a binary pointer
// one bit wider than the RAM address (the extra bit tells full from empty) and publishes its
// Gray code from a flop; the other side samples it through dmvr_sync_2ff, so it sees an old but
// never a torn value, and full/empty are pessimistic for a few edges, never wrong.
// in_ready_o and out_valid_o/out_data_o come from flops.
// Reset: wr_rst_i (synchronous to wr_clk_i) and rd_rst_i (synchronous to rd_clk_i) must both be
// asserted together, for at least 3 edges of their own clock, before either side is used.
`default_nettype none

module dmvr_fifo_async #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 16    // power of two, >= 2
) (
  input  logic             wr_clk_i,
  input  logic             wr_rst_i,
  input  logic             in_valid_i,
  output logic             in_ready_o,
  input  logic [Width-1:0] in_data_i,

  input  logic             rd_clk_i,
  input  logic             rd_rst_i,
  output logic             out_valid_o,
  input  logic             out_ready_i,
  output logic [Width-1:0] out_data_o
);

  if (Width < 1) begin : g_bad_width
    $error("dmvr_fifo_async: Width must be >= 1");
  end
  if ((Depth < 2) || ((Depth & (Depth - 1)) != 0)) begin : g_bad_depth
    $error("dmvr_fifo_async: Depth must be a power of two >= 2");
  end

  localparam int unsigned AddrWidth = (Depth >= 2) ? $clog2(Depth) : 1;  // guard Depth < 2
  localparam int unsigned PtrWidth  = AddrWidth + 1;
  // Gray code of a pointer exactly Depth ahead: the top two bits inverted.
  localparam logic [PtrWidth-1:0] FullMask = PtrWidth'(3) << (PtrWidth - 2);

  function automatic logic [PtrWidth-1:0] bin2gray(input logic [PtrWidth-1:0] bin);
    bin2gray = bin ^ (bin >> 1);
  endfunction

  logic [Width-1:0]    mem_q [0:Depth-1];
  // write domain
  logic [PtrWidth-1:0] wr_bin_q, wr_bin_d, wr_gray_q, wr_gray_d, rd_gray_wsync;
  logic                in_ready_q, in_ready_d, push;
  // read domain
  logic [PtrWidth-1:0] rd_bin_q, rd_bin_d, rd_gray_q, rd_gray_d, wr_gray_rsync;
  logic                out_valid_q, out_valid_d, ram_empty, fetch;
  logic [Width-1:0]    out_data_q;

  // ---- write domain ----

  assign in_ready_o = in_ready_q;
  assign push       = in_valid_i & in_ready_q;
  assign wr_bin_d   = wr_bin_q + PtrWidth'(push);
  assign wr_gray_d  = bin2gray(wr_bin_d);
  assign in_ready_d = (wr_gray_d != (rd_gray_wsync ^ FullMask));

  always_ff @(posedge wr_clk_i) begin
    if (wr_rst_i) begin
      wr_bin_q   <= '0;
      wr_gray_q  <= '0;
      in_ready_q <= 1'b0;  // ready one edge after reset, once the pointers are known
    end else begin
      wr_bin_q   <= wr_bin_d;
      wr_gray_q  <= wr_gray_d;
      in_ready_q <= in_ready_d;
    end
  end

  // Storage is not reset: only entries between the pointers are ever read.
  always_ff @(posedge wr_clk_i) begin
    if (push) begin
      mem_q[wr_bin_q[AddrWidth-1:0]] <= in_data_i;
    end
  end

  dmvr_sync_2ff #(
    .Width(PtrWidth)
  ) u_sync_rd2wr (
    .clk_i(wr_clk_i),
    .rst_i(wr_rst_i),
    .d_i  (rd_gray_q),
    .q_o  (rd_gray_wsync)
  );

  // ---- read domain ----
  assign out_valid_o = out_valid_q;
  assign out_data_o  = out_data_q;
  assign ram_empty   = (rd_gray_q == wr_gray_rsync);
  // Refill the output register whenever it is empty or its beat leaves now.
  assign fetch       = ~ram_empty & (~out_valid_q | out_ready_i);
  assign rd_bin_d    = rd_bin_q + PtrWidth'(fetch);
  assign rd_gray_d   = bin2gray(rd_bin_d);
  assign out_valid_d = fetch | (out_valid_q & ~out_ready_i);

  always_ff @(posedge rd_clk_i) begin
    if (rd_rst_i) begin
      rd_bin_q    <= '0;
      rd_gray_q   <= '0;
      out_valid_q <= 1'b0;
    end else begin
      rd_bin_q    <= rd_bin_d;
      rd_gray_q   <= rd_gray_d;
      out_valid_q <= out_valid_d;
    end
  end

  always_ff @(posedge rd_clk_i) begin
    if (fetch) begin
      out_data_q <= mem_q[rd_bin_q[AddrWidth-1:0]];
    end
  end

  dmvr_sync_2ff #(
    .Width(PtrWidth)
  ) u_sync_wr2rd (
    .clk_i(rd_clk_i),
    .rst_i(rd_rst_i),
    .d_i  (wr_gray_q),
    .q_o  (wr_gray_rsync)
  );

`ifndef SYNTHESIS
  InHold: assert property (@(posedge wr_clk_i) disable iff (wr_rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  OutHold: assert property (@(posedge rd_clk_i) disable iff (rd_rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
