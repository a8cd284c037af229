// dmvr_fifo_sync: single-clock first-word-fall-through FIFO holding up to Depth beats.
//   Latency   : 1 cycle in -> out (empty FIFO), one beat per cycle in and out at once
//   Interfaces: in_* write stream (valid/ready), out_* read stream (valid/ready),
//               level_o beats held (0..Depth)
//   Model     : cpp_model/include/dmvr/stream_models.h  dmvr::SyncFifoModel  (cycle-exact)
//   Test      : tests/unit/test_dmvr_fifo_sync.cpp
// Purpose: decouple a producer from a consumer by Depth beats. Every output (out_valid_o,
// out_data_o, in_ready_o, level_o) comes from a flop. Behaviour, cycle by cycle, with
// n = level_o: in_ready_o = (n < Depth), out_valid_o = (n > 0), out_data_o = oldest beat;
// n changes at each edge by (+1 if in moved) (-1 if out moved).
// Structure: a Depth-entry RAM (LUT RAM on FPGAs) behind an output register. A beat that
// arrives when both are empty bypasses the RAM into the output register; the output register
// refills from the RAM whenever it empties, so the RAM holds at most Depth-1 beats and
// wr_ptr == rd_ptr always means "RAM empty" (no extra full bit).
`default_nettype none

module dmvr_fifo_sync #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 16,   // power of two, >= 2
  localparam int unsigned LevelWidth = $clog2(Depth + 1)
) (
  input  logic                  clk_i,
  input  logic                  rst_i,

  input  logic                  in_valid_i,
  output logic                  in_ready_o,
  input  logic [Width-1:0]      in_data_i,

  output logic                  out_valid_o,
  input  logic                  out_ready_i,
  output logic [Width-1:0]      out_data_o,

  output logic [LevelWidth-1:0] level_o
);

  if (Width < 1) begin : g_bad_width
    $error("dmvr_fifo_sync: Width must be >= 1");
  end
  if ((Depth < 2) || ((Depth & (Depth - 1)) != 0)) begin : g_bad_depth
    $error("dmvr_fifo_sync: Depth must be a power of two >= 2");
  end

  localparam int unsigned AddrWidth = (Depth >= 2) ? $clog2(Depth) : 1;  // guard Depth < 2

  logic [Width-1:0]      mem_q [0:Depth-1];
  logic [AddrWidth-1:0]  wr_ptr_q, rd_ptr_q;
  logic                  out_valid_q, out_valid_d;
  logic [Width-1:0]      out_data_q;
  logic                  in_ready_q, in_ready_d;
  logic [LevelWidth-1:0] level_q, level_d;
  logic                  push, pop, out_free, ram_empty, load_from_ram, bypass, write_ram;

  assign in_ready_o  = in_ready_q;
  assign out_valid_o = out_valid_q;
  assign out_data_o  = out_data_q;
  assign level_o     = level_q;

  assign push          = in_valid_i & in_ready_q;
  assign pop           = out_valid_q & out_ready_i;
  assign out_free      = ~out_valid_q | out_ready_i;
  assign ram_empty     = (wr_ptr_q == rd_ptr_q);
  assign load_from_ram = out_free & ~ram_empty;
  assign bypass        = out_free & ram_empty & push;
  assign write_ram     = push & ~bypass;

  // Not free means a beat waits in the output register: it stays valid.
  assign out_valid_d = out_free ? (~ram_empty | push) : 1'b1;
  assign level_d     = level_q + LevelWidth'(push) - LevelWidth'(pop);
  // in_ready_o from a flop: computed from the next level, not from level_o.
  assign in_ready_d  = (level_d != LevelWidth'(Depth));

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      wr_ptr_q    <= '0;
      rd_ptr_q    <= '0;
      out_valid_q <= 1'b0;
      in_ready_q  <= 1'b1;
      level_q     <= '0;
    end else begin
      if (write_ram) begin
        wr_ptr_q <= wr_ptr_q + AddrWidth'(1);
      end
      if (load_from_ram) begin
        rd_ptr_q <= rd_ptr_q + AddrWidth'(1);
      end
      out_valid_q <= out_valid_d;
      in_ready_q  <= in_ready_d;
      level_q     <= level_d;
    end
  end

  // Storage is not reset: only entries between the pointers are ever read.
  always_ff @(posedge clk_i) begin
    if (write_ram) begin
      mem_q[wr_ptr_q] <= in_data_i;
    end
    if (load_from_ram | bypass) begin
      out_data_q <= load_from_ram ? mem_q[rd_ptr_q] : in_data_i;
    end
  end

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
  LevelBound: assert property (@(posedge clk_i) disable iff (rst_i)
                level_o <= LevelWidth'(Depth));
`endif

endmodule

`default_nettype wire
