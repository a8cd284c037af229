// dmvr_sdram_ctrl: one SDR SDRAM controller: open page, requests in order, burst length 1.
//   Latency   : a read that hits the open row leaves rsp CL + 4 cycles after its request
//               moved; one row hit per cycle
//   Interfaces: req_* requests (valid/ready), rsp_* read data in request order (valid/ready),
//               sd_* the SDRAM's pins, cfg_* timing (run time), ready_o, counters
//   Model     : sim/mem/include/dmvr/mem/sdram.h  dmvr::sim::Sdram (the part and every rule
//               it checks; a read returns the word last written there)
//   Test      : tests/unit/mem/test_dmvr_sdram_ctrl.cpp
// Purpose: docs/interfaces.md §10.3. req_data_i, LSB first: write, bank [BankBits],
// row [RowBits], column [ColBits], tag [TagBits], wdata [DataBits]. rsp_data_o: tag, rdata.
// After reset: cfg_t_init_i cycles of DESELECT, PRECHARGE ALL, InitRefreshes AUTO REFRESH,
// MODE REGISTER SET (burst length 1, sequential, CAS latency cfg_cas_latency_i), then ready_o.
// Then, one command per cycle: an AUTO REFRESH every cfg_t_refi_i cycles (PRECHARGE ALL first
// when a row is open; it goes before the next request), else the head request: its column
// command when its row is open, PRECHARGE when another row of its bank is, ACTIVE when the bank
// is closed, each as soon as its timing allows. A read is issued only with room for its data in
// the response FIFO (credits), so rsp_ready_i may stall at any time. A write follows a read's
// data by one idle cycle on dq (the bus turnaround). cfg_* must hold while not idle; every
// timing is in cycles, 1..15 (0 counts as 1), and cfg_t_refi_i below tRAS max.
// Counters (wrapping, reset 0): row_misses_o counts ACTIVEs for requests, row_hits_o column
// commands of requests that needed no ACTIVE, refreshes_o the AUTO REFRESHes after power-up;
// after power-up, stall_cycles_o the cycles in which a request waits at the head and gets no
// column command (row miss, refresh, timing, no credit), refresh_cycles_o the cycles from a
// refresh falling due to the end of its tRFC.
`default_nettype none

module dmvr_sdram_ctrl #(
  parameter  int unsigned BankBits      = 2,
  parameter  int unsigned RowBits       = 12,
  parameter  int unsigned ColBits       = 9,
  parameter  int unsigned DataBits      = 32,
  parameter  int unsigned TagBits       = 4,
  parameter  int unsigned RspDepth      = 8,   // power of two >= 2
  parameter  int unsigned InitRefreshes = 2,
  localparam int unsigned AddrBits      = (RowBits > 11) ? RowBits : 11,
  localparam int unsigned ReqBits       = 1 + BankBits + RowBits + ColBits + TagBits + DataBits,
  localparam int unsigned RspBits       = TagBits + DataBits,
  localparam int unsigned TBits         = 4
) (
  input  logic                  clk_i,
  input  logic                  rst_i,

  input  logic [1:0]            cfg_cas_latency_i,
  input  logic [TBits-1:0]      cfg_t_rcd_i,
  input  logic [TBits-1:0]      cfg_t_rp_i,
  input  logic [TBits-1:0]      cfg_t_ras_i,
  input  logic [TBits-1:0]      cfg_t_rc_i,
  input  logic [TBits-1:0]      cfg_t_rrd_i,
  input  logic [TBits-1:0]      cfg_t_wr_i,
  input  logic [TBits-1:0]      cfg_t_rfc_i,
  input  logic [TBits-1:0]      cfg_t_mrd_i,
  input  logic [15:0]           cfg_t_refi_i,
  input  logic [15:0]           cfg_t_init_i,

  input  logic                  req_valid_i,
  output logic                  req_ready_o,
  input  logic [ReqBits-1:0]    req_data_i,

  output logic                  rsp_valid_o,
  input  logic                  rsp_ready_i,
  output logic [RspBits-1:0]    rsp_data_o,

  output logic                  sd_cke_o,
  output logic                  sd_cs_n_o,
  output logic                  sd_ras_n_o,
  output logic                  sd_cas_n_o,
  output logic                  sd_we_n_o,
  output logic [BankBits-1:0]   sd_ba_o,
  output logic [AddrBits-1:0]   sd_a_o,
  output logic [DataBits/8-1:0] sd_dqm_o,
  output logic [DataBits-1:0]   sd_dq_o,
  output logic                  sd_dq_oe_o,
  input  logic [DataBits-1:0]   sd_dq_i,

  output logic                  ready_o,
  output logic [31:0]           row_hits_o,
  output logic [31:0]           row_misses_o,
  output logic [31:0]           refreshes_o,
  output logic [31:0]           stall_cycles_o,
  output logic [31:0]           refresh_cycles_o
);

  if (BankBits < 1 || RowBits < 1 || ColBits < 1 || ColBits > 10 || TagBits < 1 ||
      DataBits < 8 || DataBits % 8 != 0 || InitRefreshes < 1 || InitRefreshes > 15)
  begin : g_bad_params
    $error("dmvr_sdram_ctrl: needs BankBits, RowBits, TagBits >= 1, ColBits 1..10, DataBits a",
           " multiple of 8, InitRefreshes 1..15");
  end

  localparam int unsigned Banks    = 1 << BankBits;
  localparam int unsigned PipeLen  = 5;  // a read's data is captured CL + 1 cycles after it
  localparam int unsigned LevelBits = $clog2(RspDepth + 1);
  localparam int unsigned BankLsb  = 1;
  localparam int unsigned RowLsb   = BankLsb + BankBits;
  localparam int unsigned ColLsb   = RowLsb + RowBits;
  localparam int unsigned TagLsb   = ColLsb + ColBits;
  localparam int unsigned DataLsb  = TagLsb + TagBits;
  localparam int unsigned A10      = 10;

  typedef enum logic [1:0] {PhWait, PhRefresh, PhMode, PhRun} phase_e;

  // Timers count down to 0 and stay there. A command sets a timer to t - 1, so the command it
  // guards may go t cycles later, when the timer reads 0.
  function automatic logic [TBits-1:0] less_one(input logic [TBits-1:0] t);
    less_one = (t == '0) ? '0 : t - TBits'(1);
  endfunction

  // ---- the head request, behind a skid buffer (req_ready_o from a flop) ----
  logic               head_valid, head_take;
  logic [ReqBits-1:0] head;
  logic               head_write;
  logic [BankBits-1:0] head_bank;
  logic [RowBits-1:0] head_row;

  dmvr_skid_buffer #(.Width(ReqBits)) u_req (
    .clk_i, .rst_i,
    .in_valid_i(req_valid_i), .in_ready_o(req_ready_o), .in_data_i(req_data_i),
    .out_valid_o(head_valid), .out_ready_i(head_take), .out_data_o(head)
  );

  assign head_write = head[0];
  assign head_bank  = head[BankLsb +: BankBits];
  assign head_row   = head[RowLsb +: RowBits];

  // ---- the decision: at most one command per cycle ----
  phase_e              phase_q;
  logic [15:0]         init_q, refi_q;
  logic [3:0]          init_refs_q;
  logic                refresh_pending_q, act_for_head_q, refresh_gap_q;
  logic [TBits-1:0]    gap_q, rrd_q, turn_q;
  logic [Banks-1:0]    bank_open, bank_row_hit, bank_rcd_ok, bank_pre_ok, bank_act_ok, bank_rp_ok;
  logic                issue_act, issue_pre, pre_all, issue_read, issue_write, issue_ref;
  logic                issue_mrs, read_credit;
  logic [LevelBits-1:0] rsp_level;
  logic [LevelBits:0]  inflight_q;

  assign read_credit = (inflight_q + (LevelBits + 1)'(rsp_level)) < (LevelBits + 1)'(RspDepth);

  always_comb begin
    issue_act   = 1'b0;
    issue_pre   = 1'b0;
    pre_all     = 1'b0;
    issue_read  = 1'b0;
    issue_write = 1'b0;
    issue_ref   = 1'b0;
    issue_mrs   = 1'b0;
    unique case (phase_q)
      PhWait: begin
        if (init_q == '0) begin
          issue_pre = 1'b1;
          pre_all   = 1'b1;
        end
      end
      PhRefresh: issue_ref = (gap_q == '0) && (&bank_rp_ok);
      PhMode:    issue_mrs = (gap_q == '0);
      PhRun: begin
        if (gap_q != '0) begin
          // tRFC or tMRD: nothing goes
        end else if (refresh_pending_q) begin
          if (|bank_open) begin
            issue_pre = &(~bank_open | bank_pre_ok);
            pre_all   = 1'b1;
          end else begin
            issue_ref = &bank_rp_ok;
          end
        end else if (head_valid) begin
          if (bank_row_hit[head_bank]) begin
            if (bank_rcd_ok[head_bank]) begin
              issue_write = head_write && (turn_q == '0);
              issue_read  = !head_write && read_credit;
            end
          end else if (bank_open[head_bank]) begin
            issue_pre = bank_pre_ok[head_bank];
          end else begin
            issue_act = bank_act_ok[head_bank] && (rrd_q == '0);
          end
        end
      end
      default: ;
    endcase
  end

  assign head_take = issue_read | issue_write;

  // ---- bank state and its timers ----
  for (genvar b = 0; b < Banks; b++) begin : g_bank
    logic               open_q;
    logic [RowBits-1:0] row_q;
    logic [TBits-1:0]   rcd_q, ras_q, rc_q, rp_q, wr_q;
    logic               here, act_here, pre_here, write_here;

    assign here       = head_bank == BankBits'(b);
    assign act_here   = issue_act & here;
    assign pre_here   = issue_pre & (pre_all | here);
    assign write_here = issue_write & here;

    always_ff @(posedge clk_i) begin
      if (rst_i) begin
        open_q <= 1'b0;
        rcd_q  <= '0;
        ras_q  <= '0;
        rc_q   <= '0;
        rp_q   <= '0;
        wr_q   <= '0;
      end else begin
        open_q <= act_here | (open_q & ~pre_here);
        rcd_q  <= act_here ? less_one(cfg_t_rcd_i) : less_one(rcd_q);
        ras_q  <= act_here ? less_one(cfg_t_ras_i) : less_one(ras_q);
        rc_q   <= act_here ? less_one(cfg_t_rc_i) : less_one(rc_q);
        rp_q   <= pre_here ? less_one(cfg_t_rp_i) : less_one(rp_q);
        wr_q   <= write_here ? less_one(cfg_t_wr_i) : less_one(wr_q);
      end
    end
    always_ff @(posedge clk_i) begin
      if (act_here) row_q <= head_row;
    end

    assign bank_open[b]    = open_q;
    assign bank_row_hit[b] = open_q && (row_q == head_row);
    assign bank_rcd_ok[b]  = rcd_q == '0;
    assign bank_pre_ok[b]  = (ras_q == '0) && (wr_q == '0);
    assign bank_act_ok[b]  = (rp_q == '0) && (rc_q == '0);
    assign bank_rp_ok[b]   = rp_q == '0;
  end

  // ---- sequencing, refresh and the global timers ----
  logic refresh_due;
  assign refresh_due = (phase_q == PhRun) && (refi_q == '0);

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      phase_q           <= PhWait;
      init_q            <= cfg_t_init_i;
      init_refs_q       <= '0;
      refi_q            <= '0;
      refresh_pending_q <= 1'b0;
      act_for_head_q    <= 1'b0;
      refresh_gap_q     <= 1'b0;
      gap_q             <= '0;
      rrd_q             <= '0;
      turn_q            <= '0;
    end else begin
      init_q <= (init_q == '0) ? '0 : init_q - 16'd1;
      unique case (phase_q)
        PhWait:    if (issue_pre) phase_q <= PhRefresh;
        PhRefresh: begin
          if (issue_ref) begin
            init_refs_q <= init_refs_q + 4'd1;
            if (init_refs_q == 4'(InitRefreshes - 1)) phase_q <= PhMode;
          end
        end
        PhMode:    if (issue_mrs) phase_q <= PhRun;
        default:   ;
      endcase
      if (issue_mrs || refresh_due) refi_q <= cfg_t_refi_i - 16'd1;
      else if (refi_q != '0) refi_q <= refi_q - 16'd1;
      refresh_pending_q <= refresh_due | (refresh_pending_q & ~(issue_ref && phase_q == PhRun));
      act_for_head_q    <= issue_act | (act_for_head_q & ~head_take);
      if (issue_ref || issue_mrs) refresh_gap_q <= issue_ref;  // whose gap_q is running
      gap_q  <= issue_ref ? less_one(cfg_t_rfc_i)
              : issue_mrs ? less_one(cfg_t_mrd_i) : less_one(gap_q);
      rrd_q  <= issue_act ? less_one(cfg_t_rrd_i) : less_one(rrd_q);
      turn_q <= issue_read ? TBits'(cfg_cas_latency_i) + TBits'(1) : less_one(turn_q);
    end
  end

  // ---- the pins, all from flops ----
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      sd_cs_n_o  <= 1'b1;
      sd_ras_n_o <= 1'b1;
      sd_cas_n_o <= 1'b1;
      sd_we_n_o  <= 1'b1;
      sd_dq_oe_o <= 1'b0;
    end else begin
      // {ras_n, cas_n, we_n}: ACTIVE 011, READ 101, WRITE 100, PRECHARGE 010, REFRESH 001,
      // MODE REGISTER SET 000.
      sd_cs_n_o  <= ~(issue_act | issue_pre | issue_read | issue_write | issue_ref | issue_mrs);
      sd_ras_n_o <= ~(issue_act | issue_pre | issue_ref | issue_mrs);
      sd_cas_n_o <= ~(issue_read | issue_write | issue_ref | issue_mrs);
      sd_we_n_o  <= ~(issue_pre | issue_write | issue_mrs);
      sd_dq_oe_o <= issue_write;
    end
  end

  always_ff @(posedge clk_i) begin
    sd_ba_o <= head_bank;
    sd_dq_o <= head[DataLsb +: DataBits];
    sd_a_o  <= '0;
    if (issue_act) begin
      sd_a_o[RowBits-1:0] <= head_row;
    end else if (issue_read || issue_write) begin
      sd_a_o[ColBits-1:0] <= head[ColLsb +: ColBits];
    end else if (issue_pre) begin
      sd_a_o[A10] <= pre_all;
    end else if (issue_mrs) begin
      sd_a_o[6:4] <= {1'b0, cfg_cas_latency_i};  // burst length 1, sequential, burst writes
    end
  end

  assign sd_cke_o = 1'b1;
  assign sd_dqm_o = '0;

  // ---- read data: captured from dq, then into the response FIFO ----
  logic [PipeLen-1:0]         rd_pipe_q;
  logic [PipeLen*TagBits-1:0] rd_tag_q;
  logic [DataBits-1:0]        rdata_q;
  logic                       rsp_push, rsp_in_ready;
  logic [2:0]                 capture_at;

  assign capture_at = {1'b0, cfg_cas_latency_i} + 3'd1;
  assign rsp_push   = rd_pipe_q[capture_at];

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      rd_pipe_q  <= '0;
      inflight_q <= '0;
    end else begin
      rd_pipe_q  <= {rd_pipe_q[PipeLen-2:0], issue_read};
      inflight_q <= inflight_q + (LevelBits + 1)'(issue_read) - (LevelBits + 1)'(rsp_push);
    end
  end
  always_ff @(posedge clk_i) begin
    rd_tag_q <= {rd_tag_q[(PipeLen-1)*TagBits-1:0], head[TagLsb +: TagBits]};
    rdata_q  <= sd_dq_i;
  end

  dmvr_fifo_sync #(.Width(RspBits), .Depth(RspDepth)) u_rsp (
    .clk_i, .rst_i,
    .in_valid_i(rsp_push), .in_ready_o(rsp_in_ready),
    .in_data_i({rdata_q, rd_tag_q[capture_at*TagBits +: TagBits]}),
    .out_valid_o(rsp_valid_o), .out_ready_i(rsp_ready_i), .out_data_o(rsp_data_o),
    .level_o(rsp_level)
  );

  // ---- counters ----
  logic [31:0] row_hits_q, row_misses_q, refreshes_q, stall_cycles_q, refresh_cycles_q;
  logic        row_hit, running, stalled, refreshing;
  assign row_hit    = head_take & ~act_for_head_q;
  assign running    = phase_q == PhRun;
  assign stalled    = running & head_valid & ~head_take;
  assign refreshing = running & (refresh_pending_q | (refresh_gap_q & (gap_q != '0)));
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      row_hits_q       <= '0;
      row_misses_q     <= '0;
      refreshes_q      <= '0;
      stall_cycles_q   <= '0;
      refresh_cycles_q <= '0;
    end else begin
      row_hits_q       <= row_hits_q + 32'(row_hit);
      row_misses_q     <= row_misses_q + 32'(issue_act);
      refreshes_q      <= refreshes_q + 32'(issue_ref && running);
      stall_cycles_q   <= stall_cycles_q + 32'(stalled);
      refresh_cycles_q <= refresh_cycles_q + 32'(refreshing);
    end
  end
  assign row_hits_o       = row_hits_q;
  assign row_misses_o     = row_misses_q;
  assign refreshes_o      = refreshes_q;
  assign stall_cycles_o   = stall_cycles_q;
  assign refresh_cycles_o = refresh_cycles_q;
  assign ready_o          = running;

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            req_valid_i && !req_ready_o |=> req_valid_i && $stable(req_data_i));
  CreditKept: assert property (@(posedge clk_i) disable iff (rst_i)
                rsp_push |-> rsp_in_ready);
  CasLatency: assert property (@(posedge clk_i) disable iff (rst_i)
                cfg_cas_latency_i == 2'd2 || cfg_cas_latency_i == 2'd3);
  RefreshKept: assert property (@(posedge clk_i) disable iff (rst_i)
                 !(refresh_due && refresh_pending_q));
`endif

endmodule

`default_nettype wire
