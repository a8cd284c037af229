// dmvr_displace_divider: the scan displacement unit's divider, restoring, one quotient bit per
// pipeline stage: quotient = floor(dividend / divisor), fully pipelined.
//   Latency   : QuotBits enabled edges dividend_i -> quotient_o, remainder_o, overflow_o; one
//               division per enabled edge; side_i -> side_o with the same latency
//   Interfaces: en_i global enable (no valid/ready: the enclosing unit carries its valid bit
//               and fields through side_i/side_o)
//   Model     : cpp_model/include/dmvr/fixed/int_div.h  dmvr::divide_restoring()  (bit-exact)
//   Test      : tests/unit/displace/test_dmvr_displace_divider.cpp
// Purpose: docs/interfaces.md §12.5. The unit's three divisions are instances: an edge or span
//   point's parameter t = floor(num·2^LERP_BITS / den) (num <= den), a texture coordinate
//   |u·q|·2^UNIT_FRAC_BITS / q (signs and saturation outside), and a crossing's position.
//   The bits of the dividend above the quotient's are the initial remainder; when it is not
//   below the divisor the quotient does not fit in QuotBits, overflow_o says so and
//   quotient_o is don't care (the caller saturates). A divisor of 0 overflows.
// Stage i takes bit QuotBits - 1 - i of the dividend into the remainder r (r < divisor before
//   and after): t = 2r + bit; t >= divisor gives quotient bit 1 and r = t - divisor. The
//   dividend's low bits move up one place per stage, so each stage takes the top one.
`default_nettype none

module dmvr_displace_divider #(
  parameter int unsigned DividendBits = 51,  // the dividend, unsigned, QuotBits+1..64
  parameter int unsigned DivisorBits  = 27,  // the divisor, unsigned, 1..63
  parameter int unsigned QuotBits     = 25,  // quotient bits, one stage each, 2..63
  parameter int unsigned SideWidth    = 1    // carried unchanged, aligned with the result
) (
  input  logic                    clk_i,
  input  logic                    rst_i,     // clears the side band only

  input  logic                    en_i,      // every stage register moves at this edge
  input  logic [DividendBits-1:0] dividend_i,
  input  logic [DivisorBits-1:0]  divisor_i,
  input  logic [SideWidth-1:0]    side_i,
  output logic [QuotBits-1:0]     quotient_o,
  output logic [DivisorBits-1:0]  remainder_o,
  output logic                    overflow_o,  // dividend >= divisor·2^QuotBits
  output logic [SideWidth-1:0]    side_o
);

  if (QuotBits < 2 || QuotBits >= DividendBits || DividendBits > 64) begin : g_bad_bits
    $error("dmvr_displace_divider: need 2 <= QuotBits < DividendBits <= 64");
  end
  if (DivisorBits < 1 || DivisorBits > 63) begin : g_bad_divisor_bits
    $error("dmvr_displace_divider: DivisorBits must be in 1..63");
  end
  if (SideWidth < 1) begin : g_bad_side_width
    $error("dmvr_displace_divider: SideWidth must be >= 1");
  end

  localparam int unsigned HighBits = DividendBits - QuotBits;  // the initial remainder's
  localparam int unsigned WideBits = (HighBits > DivisorBits ? HighBits : DivisorBits) + 1;

  // Stage i's registers: remainder, the quotient so far, overflow and the side band; and but
  // for the last, the divisor and the dividend bits still to take, the next at the top.
  logic [DivisorBits-1:0] r_q    [QuotBits];
  logic [DivisorBits-1:0] d_q    [QuotBits-1];
  logic [QuotBits-1:0]    low_q  [QuotBits-1];
  logic [QuotBits-1:0]    quot_q [QuotBits];
  logic                   over_q [QuotBits];
  logic [SideWidth-1:0]   side_q [QuotBits];

  // Overflow when the initial remainder is not below the divisor (or the divisor is 0).
  logic [WideBits-1:0] high_in, divisor_in;
  assign high_in    = WideBits'(dividend_i[DividendBits-1 -: HighBits]);
  assign divisor_in = WideBits'(divisor_i);

  for (genvar i = 0; i < QuotBits; i++) begin : g_stage
    logic [DivisorBits-1:0] r_in, d_in;
    logic [QuotBits-1:0]    low_in, quot_in;
    logic                   over_in;
    logic [SideWidth-1:0]   side_in;
    logic [DivisorBits:0]   t;
    if (i == 0) begin : g_first
      assign r_in    = DivisorBits'(dividend_i[DividendBits-1 -: HighBits]);
      assign d_in    = divisor_i;
      assign low_in  = dividend_i[QuotBits-1:0];
      assign quot_in = '0;
      assign over_in = high_in >= divisor_in;
      assign side_in = side_i;
    end else begin : g_next
      assign r_in    = r_q[i-1];
      assign d_in    = d_q[i-1];
      assign low_in  = low_q[i-1];
      assign quot_in = quot_q[i-1];
      assign over_in = over_q[i-1];
      assign side_in = side_q[i-1];
    end
    assign t = {r_in, low_in[QuotBits-1]};
    if (i + 1 < QuotBits) begin : g_carry
      always_ff @(posedge clk_i) begin
        if (en_i) begin
          d_q[i]   <= d_in;
          low_q[i] <= low_in << 1;
        end
      end
    end
    always_ff @(posedge clk_i) begin
      if (en_i) begin
        over_q[i] <= over_in;
        if (t >= {1'b0, d_in}) begin
          r_q[i]    <= DivisorBits'(t - {1'b0, d_in});
          quot_q[i] <= quot_in | (QuotBits'(1) << (QuotBits - 1 - i));
        end else begin
          r_q[i]    <= DivisorBits'(t);
          quot_q[i] <= quot_in;
        end
      end
    end
    always_ff @(posedge clk_i) begin
      if (rst_i) side_q[i] <= '0;
      else if (en_i) side_q[i] <= side_in;
    end
  end

  assign quotient_o  = quot_q[QuotBits-1];
  assign remainder_o = r_q[QuotBits-1];
  assign overflow_o  = over_q[QuotBits-1];
  assign side_o      = side_q[QuotBits-1];

endmodule

`default_nettype wire
