// dmvr_rsqrt: 1/sqrt(q) ~ y·2^-(R+k) by a seed table and Newton steps, fully pipelined.
//   Latency   : Latency = 3 + 3·NEWTON_STEPS enabled edges q_i -> y_o, k_o (9 by default, 6 in
//               narrow), one q per enabled edge; side_i -> side_o with the same latency
//   Interfaces: en_i global enable (no valid/ready: the enclosing unit carries its valid bit
//               and fields through side_i/side_o); seed_* host write port of the SEED table
//   Model     : cpp_model/include/dmvr/fixed/rsqrt.h  dmvr::rsqrt()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_rsqrt.cpp
// Purpose: docs/interfaces.md §8.2 with R = RSQRT_FRAC, S = RSQRT_SEED_BITS, for an unsigned
//   q of QBits bits (2..64). Shared by the ray caster (q = d·d) and the surface normal (g2).
//   k = floor((bitlen(q) - 1)/2); m = q·2^R / 4^k (truncated), 2^R <= m < 2^(R+2);
//   y = SEED[(m >> (R + 2 - S)) - 2^(S-2)]; then NEWTON_STEPS times
//   y = asr_trn(y·(3·2^R - asr_trn(m·asr_trn(y·y, R), R)), R + 1).
//   q = 0 gives don't-care y and k (the seed address may even lie past the table).
// Ports (besides the list the lead fixed, rst_i: it clears the side band so that a valid bit
//   carried in side_i is 0 at side_o until real data arrives, and the delay lines of k, m
//   and y for the reason given at s1..s3; the results y_o, k_o stay don't care until then):
//   seed_we_i, seed_addr_i [SeedAddrBits], seed_data_i [R+1] u(R+1).R: SEED[seed_addr_i] =
//     seed_data_i at the edge (host load between frames; addresses >= SeedEntries are ignored).
//     Every entry of the host's table (make_rsqrt_seed) is below 2^R, so bit R must be 0
//     (asserted) and only bits [R-1:0] are stored.
//   en_i: every stage register (and the seed read register) moves at an edge with en_i = 1 and
//     holds otherwise, so q_i/side_i taken at an enabled edge appear at y_o/k_o/side_o after
//     exactly Latency enabled edges.
//   q_i [QBits] unsigned, side_i [SideWidth] (carried unchanged, aligned with the result).
//   y_o [YBits] unsigned, YBits = R; k_o [KBits], KBits = $clog2(QBits) (k < QBits/2).
// YBits = R is enough (and minimal: y reaches 2^R - 1 at q = 4^j, and y >= 2^(R-1) - 1):
//   let M = m/2^R (1 <= M < 4), Y = y/2^R. The seed is below 2^R (it is round(2^R/sqrt(c))
//   at the centre c >= 1 + 2^(1-S) of its cell), and |M - c| <= 2^(1-S) <= 1/4 gives
//   M·Y^2 < 1.21. A step: t1 = floor(y^2/2^R) > y^2/2^R - 1, t2 = floor(m·t1/2^R) >
//   m·y^2/2^(2R) - M - 1, so y·(3·2^R - t2) < 2^(2R)·Y(3 - M·Y^2) + y·(M + 1) <=
//   2^(2R+1)/sqrt(M) + (2^R + 1)·5, which is below 2^(2R+1) (so the new y < 2^R) whenever
//   2^(2R+1)(1 - 1/sqrt(M)) >= 2^(2R+1)(M - 1)/6 exceeds 5(2^R + 1), i.e. whenever
//   m >= 2^R + 16; the sixteen m below that were enumerated for every R 12..28, S 3..12,
//   NEWTON_STEPS 0..4 (and every m for the default and narrow configurations): y < 2^R there
//   too. The same bounds keep M·Y^2 < 1.01 after a step (the exact step maps z = M·Y^2 to
//   z(3 - z)^2/4 <= 1), so t2 < 1.21·2^R < 3·2^R: the difference d = 3·2^R - t2 lies between
//   1.79·2^R and 3·2^R and is computed unsigned in R+2 bits, and y > 0.
// Intermediate widths (all unsigned, no signed arithmetic anywhere, so the DSP mapping of the
//   xc7 netlist has no sign handling to get wrong): y, t1 [R]; m [R+2]; y·y [2R]; m·t1 [2R+2];
//   t2, d [R+2]; y·d [2R+2] whose bits [R+1 +: R] are the new y (its top bit is 0, as shown).
// Stages: s1 k (leading-one search of q, by pairs of bits); s2 m (shift of q·2^R by 2k);
//   s3 seed read (a registered read of the table, in distributed RAM); then per Newton
//   step three registered products: t1, t2, y.
`default_nettype none

module dmvr_rsqrt #(
  parameter  int unsigned QBits        = 64,  // width of q (unsigned), 2..64
  parameter  int unsigned SideWidth    = 1,   // carried unchanged, aligned with the result
  localparam int unsigned R            = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S            = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned N            = dmvr_fixed_pkg::NEWTON_STEPS,
  localparam int unsigned SeedEntries  = 3 << (S - 2),
  localparam int unsigned SeedAddrBits = $clog2(SeedEntries),
  localparam int unsigned KBits        = $clog2(QBits),  // k = floor((bitlen(q)-1)/2) < QBits/2
  localparam int unsigned YBits        = R,              // y < 2^R: see the header
  localparam int unsigned Latency      = 3 + 3 * N
) (
  input  logic                    clk_i,
  input  logic                    rst_i,        // clears side band registers only

  input  logic                    seed_we_i,    // host load of SEED[seed_addr_i]
  input  logic [SeedAddrBits-1:0] seed_addr_i,
  input  logic [R:0]              seed_data_i,  // u(R+1).R, below 2^R

  input  logic                    en_i,         // every stage register moves at this edge
  input  logic [QBits-1:0]        q_i,          // q > 0; q = 0 gives don't-care y, k
  input  logic [SideWidth-1:0]    side_i,
  output logic [YBits-1:0]        y_o,
  output logic [KBits-1:0]        k_o,
  output logic [SideWidth-1:0]    side_o
);

  if (QBits < 2 || QBits > 64) begin : g_bad_qbits
    $error("dmvr_rsqrt: QBits must be in 2..64");
  end
  if (SideWidth < 1) begin : g_bad_side_width
    $error("dmvr_rsqrt: SideWidth must be >= 1");
  end
  if (S < 3 || S > R) begin : g_bad_seed_bits
    $error("dmvr_rsqrt: RSQRT_SEED_BITS must be in 3..RSQRT_FRAC");
  end

  localparam int unsigned MBits = R + 2;
  localparam int unsigned Pairs = (QBits + 1) / 2;        // bit pairs of q, the top one maybe half
  localparam int unsigned QeBits = 2 * Pairs + R;          // q·2^R, padded to whole pairs
  localparam logic [MBits-1:0] Three = MBits'(3) << R;     // 3·2^R
  localparam logic [SeedAddrBits-1:0] SeedBase = SeedAddrBits'(1) << (S - 2);  // 2^(S-2)

  // ---- Side band: a plain shift register of Latency enabled edges, cleared by reset. ----
  logic [Latency*SideWidth-1:0] side_q;
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      side_q <= '0;
    end else if (en_i) begin
      side_q[0 +: SideWidth] <= side_i;
      for (int i = 1; i < Latency; i++) begin
        side_q[i*SideWidth +: SideWidth] <= side_q[(i-1)*SideWidth +: SideWidth];
      end
    end
  end
  assign side_o = side_q[(Latency-1)*SideWidth +: SideWidth];

  // ---- s1: k = index of the highest non-zero pair of bits of q. ----
  logic [2*Pairs-1:0] q_pad;
  logic [KBits-1:0]   k_d, s1_k_q, s2_k_q, s3_k_q;
  logic [QBits-1:0]   s1_q_q;
  assign q_pad = (2 * Pairs)'(q_i);
  always_comb begin
    k_d = '0;
    for (int j = 0; j < Pairs; j++) begin
      if (q_pad[2*j +: 2] != 2'b00) k_d = KBits'(j);
    end
  end

  // ---- s2: m = (q·2^R) >> 2k, bits 2k .. 2k + R + 1 of q·2^R. ----
  logic [QeBits-1:0] s1_qe;
  logic [MBits-1:0]  m_d, s2_m_q, s3_m_q;
  assign s1_qe = {(2 * Pairs)'(s1_q_q), {R{1'b0}}};
  // 2k + R + 2 <= 2·Pairs + R: the select stays inside s1_qe.
  assign m_d   = s1_qe[2*s1_k_q +: MBits];

  // ---- s3: the seed, a registered read of the table at the top S bits of m, less 2^(S-2). ----
  // Distributed RAM: it is small, and Yosys 0.23's cells_sim.v has no behavioural RAMB18E1,
  // so a block RAM here would leave the xc7 netlist run unsimulatable.
  (* ram_style = "distributed" *)
  logic [R-1:0]            seed_mem [SeedEntries];
  logic [SeedAddrBits-1:0] seed_rd_addr;
  logic [R-1:0]            s3_y_q;
  assign seed_rd_addr = SeedAddrBits'(s2_m_q[MBits-1 -: S]) - SeedBase;

  always_ff @(posedge clk_i) begin
    if (seed_we_i) begin
      seed_mem[seed_addr_i] <= seed_data_i[R-1:0];
    end
  end

  always_ff @(posedge clk_i) begin
    if (en_i) begin
      s1_q_q <= q_i;
      s3_y_q <= seed_mem[seed_rd_addr];
    end
  end

  // Delay lines (k, m; y beside the products below) are reset although they are datapath:
  // Yosys 0.23's xilinx_srl turns a chain of three or more enabled flops into SRL16E cells
  // with CE tied to 1 (checked on this unit's xc7 netlist: k_o moved at edges without en_i),
  // and a flop with a reset cannot become an SRL.
  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s1_k_q <= '0;
      s2_m_q <= '0;
      s2_k_q <= '0;
      s3_m_q <= '0;
      s3_k_q <= '0;
    end else if (en_i) begin
      s1_k_q <= k_d;
      s2_m_q <= m_d;
      s2_k_q <= s1_k_q;
      s3_m_q <= s2_m_q;
      s3_k_q <= s2_k_q;
    end
  end

  // ---- Newton steps: n = 0 .. N-1, three registered products each. ----
  // Stage values between steps: y (R bits), m (R+2 bits), k.
  logic [(N+1)*R-1:0]     ny;
  logic [(N+1)*MBits-1:0] nm;
  logic [(N+1)*KBits-1:0] nk;
  assign ny[0 +: R]     = s3_y_q;
  assign nm[0 +: MBits] = s3_m_q;
  assign nk[0 +: KBits] = s3_k_q;

  for (genvar n = 0; n < N; n++) begin : g_newton
    logic [R-1:0]     y_in;
    logic [MBits-1:0] m_in;
    logic [KBits-1:0] k_in;
    assign y_in = ny[n*R +: R];
    assign m_in = nm[n*MBits +: MBits];
    assign k_in = nk[n*KBits +: KBits];

    // a: t1 = floor(y·y / 2^R).
    logic [2*R-1:0]   yy;
    logic [R-1:0]     a_t1_q, a_y_q;
    logic [MBits-1:0] a_m_q;
    logic [KBits-1:0] a_k_q;
    logic             unused_yy;
    assign yy        = {{R{1'b0}}, y_in} * {{R{1'b0}}, y_in};
    assign unused_yy = ^yy[R-1:0];  // truncated

    // b: t2 = floor(m·t1 / 2^R), then d = 3·2^R - t2 (positive: see the header).
    logic [2*R+1:0]   mt;
    logic [MBits-1:0] b_d_q;
    logic [R-1:0]     b_y_q;
    logic [KBits-1:0] b_k_q;
    logic             unused_mt;
    assign mt        = {{R{1'b0}}, a_m_q} * {{(R + 2){1'b0}}, a_t1_q};
    assign unused_mt = ^mt[R-1:0];

    // c: y = floor(y·d / 2^(R+1)).
    logic [2*R+1:0]   yd;
    logic [R-1:0]     c_y_q;
    logic [MBits-1:0] c_m_q;
    logic [KBits-1:0] c_k_q;
    logic             unused_yd;
    assign yd        = {{(R + 2){1'b0}}, b_y_q} * {{R{1'b0}}, b_d_q};
    assign unused_yd = ^{yd[2*R+1], yd[R:0]};  // truncated; the top bit is 0

    // m travels beside b and c for the next step.
    logic [MBits-1:0] b_m_q;

    always_ff @(posedge clk_i) begin
      if (en_i) begin
        a_t1_q <= yy[R +: R];
        b_d_q  <= Three - mt[R +: MBits];
        c_y_q  <= yd[R+1 +: R];
      end
    end

    // Delay lines: reset, see s1..s3.
    always_ff @(posedge clk_i) begin
      if (rst_i) begin
        a_y_q <= '0;
        a_m_q <= '0;
        a_k_q <= '0;
        b_y_q <= '0;
        b_m_q <= '0;
        b_k_q <= '0;
        c_m_q <= '0;
        c_k_q <= '0;
      end else if (en_i) begin
        a_y_q <= y_in;
        a_m_q <= m_in;
        a_k_q <= k_in;
        b_y_q <= a_y_q;
        b_m_q <= a_m_q;
        b_k_q <= a_k_q;
        c_m_q <= b_m_q;
        c_k_q <= b_k_q;
      end
    end

    assign ny[(n+1)*R +: R]         = c_y_q;
    assign nm[(n+1)*MBits +: MBits] = c_m_q;
    assign nk[(n+1)*KBits +: KBits] = c_k_q;
  end

  assign y_o = ny[N*R +: R];
  assign k_o = nk[N*KBits +: KBits];

  // The last step's m is not needed.
  logic unused_m;
  assign unused_m = ^{nm[N*MBits +: MBits], seed_data_i[R]};

`ifndef SYNTHESIS
  SeedBelowOne: assert property (@(posedge clk_i) seed_we_i |-> !seed_data_i[R]);
`endif

endmodule

`default_nettype wire
