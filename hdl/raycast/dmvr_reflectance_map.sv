// dmvr_reflectance_map: the two lighting factors of the reflectance-map illumination, looked up
// in a cube map over the gradient's direction and blended bilinearly.
//   Latency   : 8 + dmvr_rsqrt's latency (3 + 3·NEWTON_STEPS) cycles in -> out: 17 by default,
//               14 in narrow (major axis | g_a² | rsqrt | products | rounding shift | cell and
//               bank addresses | map read | x blend | y blend into the output register), one
//               beat per cycle
//   Interfaces: in_* gradient and side band (valid/ready), out_* the factors and the input beat
//               (valid/ready), seed_* host write port of the rsqrt SEED table, refl_* host write
//               port of REFL_DIFFUSE and REFL_SPECULAR
//   Model     : cpp_model/include/dmvr/fixed/reflectance_map.h  dmvr::reflectance_factors()
//               (bit-exact for every gradient g != 0)
//   Test      : tests/unit/raycast/test_dmvr_reflectance_map.cpp
// Purpose: docs/interfaces.md §8.6 (reflectance-map variant) with G = GRADIENT_BITS,
//   W = WEIGHT_BITS, NF = NORMAL_FRAC, R = RSQRT_FRAC, S = RSQRT_SEED_BITS, M = REFL_FACE_BITS,
//   GW = G + W.
//   in_data_i, LSB first: gradient[3 x GW] (x, y, z, s(GW).W), then the side band [SideWidth].
//   out_data_o, LSB first: diffuse[NF+2] (u(NF+2).NF, ambient included), specular[NF+1]
//   (u(NF+1).NF), then in_data_i unchanged. g = 0 gives don't-care factors.
//   refl_we_i, refl_sel_i (0 REFL_DIFFUSE, 1 REFL_SPECULAR), refl_addr_i [21] = i | j << 9 |
//   face << 18 (entry (face, i, j) of the face's (2^M+1)² grid), refl_data_i [NF+2] (specular
//   keeps bits [NF:0]): one entry per edge, between frames; i or j above 2^M or face above 5
//   are ignored.
//   Per beat, with the model's names: a the major axis (largest |g_a|, ties to the lower),
//   face 2a + (g_a > 0), (y, k) = rsqrt(g_a²), u = asr_rnd(-g_b·y, R + k - NF), v from g_c,
//   then x = clamp((u + 2^NF)·2^(M-1), 0, 2^(M+NF)), i = min(x >> NF, 2^M - 1),
//   fx = x - i·2^NF (j, fy from v), and per table asr_rnd(row0·(2^NF - fy) + row1·fy, 2NF),
//   row0 = e(i, j)·(2^NF - fx) + e(i+1, j)·fx, row1 from j + 1.
// The four entries of a blend differ in (i mod 2, j mod 2): each table is four banks, bank
//   i mod 2 + 2·(j mod 2) holding entry (face, i, j) at (face·H + j/2)·H + i/2, H = 2^(M-1) + 1
//   (the even grid lines; the odd banks leave their last line unused), read in one cycle.
//   Distributed RAM, as the other tables (Yosys 0.23's cells_sim.v cannot simulate RAMB18E1).
// Unsigned datapath, as dmvr_surface_normal: with P = |g_b|·y and s = R + k - NF,
//   |u| = floor((P + 2^(s-1) - 1) / 2^s) for g_b >= 0 (u <= 0) and floor((P + 2^(s-1)) / 2^s)
//   for g_b < 0 (u >= 0; s = 0 adds nothing); |u| <= |g_b|/|g_a|·2^NF·(1 + the rsqrt's error)
//   < 2^(NF+1) (asserted).
//   Then u + 2^NF <= 0 gives x = 0 and u + 2^NF >= 2^(NF+1) the clamp (i = 2^M - 1,
//   fx = 2^NF); in between x = (u + 2^NF)·2^(M-1) < 2^(M+NF).
// Flow control: one global enable, the output skid buffer's registered ready (also in_ready_o),
//   moves every stage register, those of the rsqrt and the map's read registers included.
`default_nettype none

module dmvr_reflectance_map #(
  parameter  int unsigned SideWidth    = 1,
  // The map's banks in block RAM (synthesis) or distributed RAM (netlist simulation: Yosys
  // 0.23 has no simulation model of RAMB18E1).
  parameter  bit          BlockRam     = 1'b1,
  // Derived, do not override: the stream widths.
  localparam int unsigned G            = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned W            = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned NF           = dmvr_fixed_pkg::NORMAL_FRAC,
  localparam int unsigned R            = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S            = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned M            = dmvr_fixed_pkg::REFL_FACE_BITS,
  localparam int unsigned GW           = G + W,
  localparam int unsigned SeedAddrBits = $clog2(3 << (S - 2)),
  localparam int unsigned InWidth      = 3 * GW + SideWidth,
  localparam int unsigned OutWidth     = (NF + 2) + (NF + 1) + InWidth
) (
  input  logic                    clk_i,
  input  logic                    rst_i,

  input  logic                    seed_we_i,
  input  logic [SeedAddrBits-1:0] seed_addr_i,
  input  logic [R:0]              seed_data_i,
  input  logic                    refl_we_i,
  input  logic                    refl_sel_i,
  input  logic [20:0]             refl_addr_i,
  input  logic [NF+1:0]           refl_data_i,

  input  logic                    in_valid_i,
  output logic                    in_ready_o,
  input  logic [InWidth-1:0]      in_data_i,

  output logic                    out_valid_o,
  input  logic                    out_ready_i,
  output logic [OutWidth-1:0]     out_data_o
);

  if (SideWidth < 1) begin : g_bad_side_width
    $error("dmvr_reflectance_map: SideWidth must be >= 1");
  end
  if (NF > R || NF < 1 || 2 * GW > 64 || M < 1 || M > 8 || M > NF + 1) begin : g_bad_formats
    $error("dmvr_reflectance_map: needs 1 <= NF <= R, 2(G+W) <= 64, 1 <= M <= min(8, NF + 1)");
  end

  localparam int unsigned G2W    = 2 * GW;
  localparam int unsigned KBits  = $clog2(G2W);              // dmvr_rsqrt's k_o
  localparam int unsigned PW     = GW + R;                   // |g_b|·y
  localparam int unsigned SumW   = PW + 1;                   // P + 2^(s-1)
  localparam int unsigned ShW    = KBits + 1 + $clog2(R + 1);  // s = R - NF + k
  localparam int unsigned H      = (1 << (M - 1)) + 1;       // grid lines per bank and axis
  localparam int unsigned Depth  = 6 * H * H;                // entries per bank
  localparam int unsigned BA     = $clog2(Depth);
  localparam int unsigned DW     = NF + 2;                   // a diffuse entry
  localparam int unsigned SW     = NF + 1;                   // a specular entry
  localparam int unsigned RowW   = DW + NF + 1;              // e·(2^NF - f) + e'·f
  localparam int unsigned BlendW = RowW + NF + 1;            // row0·(2^NF - fy) + row1·fy
  localparam int unsigned RsSide = InWidth + 3 + 2 * GW + 3 + 1;
  localparam logic [NF:0]       FOne   = (NF + 1)'(1) << NF;
  localparam logic [BlendW-1:0] RndBlend = BlendW'(1) << (2 * NF - 1);

  logic en;
  logic skid_ready;
  assign en         = skid_ready;
  assign in_ready_o = en;

  // ---- the map: two tables of four banks ----
  // Bank address of the entry (face, 2·ii + parity, 2·jj + parity).
  function automatic logic [BA-1:0] bank_address(logic [2:0] face, logic [M-1:0] jj,
                                                 logic [M-1:0] ii);
    logic [BA-1:0] line;
    line = BA'(face) * BA'(H) + BA'(jj);
    bank_address = line * BA'(H) + BA'(ii);
  endfunction

  logic [8:0] w_i, w_j;
  logic [2:0] w_face;
  logic       w_in_range;
  logic [1:0] w_bank;
  logic [BA-1:0] w_addr;
  assign {w_face, w_j, w_i} = refl_addr_i;
  assign w_in_range = w_i <= 9'(1 << M) && w_j <= 9'(1 << M) && w_face <= 3'd5;
  assign w_bank     = {w_j[0], w_i[0]};
  assign w_addr     = bank_address(w_face, w_j[M:1], w_i[M:1]);

  logic [4*BA-1:0] rd_addr;       // per bank, from stage 4
  logic [4*DW-1:0] rd_diffuse;    // per bank, registered reads
  logic [4*SW-1:0] rd_specular;
  for (genvar b = 0; b < 4; b++) begin : g_bank
    logic we_diffuse, we_specular;
    assign we_diffuse  = refl_we_i && w_in_range && w_bank == 2'(b) && !refl_sel_i;
    assign we_specular = refl_we_i && w_in_range && w_bank == 2'(b) && refl_sel_i;
    // The same RAMs twice, as the attribute cannot take a parameter.
    if (BlockRam) begin : g_block
      (* ram_style = "block" *)
      logic [DW-1:0] diffuse [Depth];
      (* ram_style = "block" *)
      logic [SW-1:0] specular [Depth];
      always_ff @(posedge clk_i) begin
        if (we_diffuse) diffuse[w_addr] <= refl_data_i;
        if (we_specular) specular[w_addr] <= refl_data_i[SW-1:0];
        if (en) begin
          rd_diffuse[b * DW +: DW]  <= diffuse[rd_addr[b * BA +: BA]];
          rd_specular[b * SW +: SW] <= specular[rd_addr[b * BA +: BA]];
        end
      end
    end else begin : g_distributed
      (* ram_style = "distributed" *)
      logic [DW-1:0] diffuse [Depth];
      (* ram_style = "distributed" *)
      logic [SW-1:0] specular [Depth];
      always_ff @(posedge clk_i) begin
        if (we_diffuse) diffuse[w_addr] <= refl_data_i;
        if (we_specular) specular[w_addr] <= refl_data_i[SW-1:0];
        if (en) begin
          rd_diffuse[b * DW +: DW]  <= diffuse[rd_addr[b * BA +: BA]];
          rd_specular[b * SW +: SW] <= specular[rd_addr[b * BA +: BA]];
        end
      end
    end
  end
  logic unused_w;
  assign unused_w = refl_data_i[NF+1] & refl_sel_i;

  // ---- stage 0: |g_i|, the major axis ----
  logic [3*GW-1:0] in_ga;
  logic [2:0]      in_neg;
  for (genvar i = 0; i < 3; i++) begin : g_abs
    logic [GW-1:0] gi;
    assign gi = in_data_i[i * GW +: GW];
    assign in_neg[i] = gi[GW-1];
    assign in_ga[i * GW +: GW] = gi[GW-1] ? GW'(-gi) : gi;  // |g_i| <= 2^(GW-1) fits GW bits
  end

  logic [1:0]    axis;
  logic [GW-1:0] ga0, ga1, ga2;
  assign {ga2, ga1, ga0} = in_ga;
  always_comb begin
    axis = 2'd0;
    if (ga1 > ga0) axis = 2'd1;
    if (ga2 > (axis == 2'd1 ? ga1 : ga0)) axis = 2'd2;
  end

  logic                s0_valid_q, s0_pos_q;
  logic [GW-1:0]       s0_major_q, s0_mb_q, s0_mc_q;
  logic                s0_nb_q, s0_nc_q;
  logic [1:0]          s0_axis_q;
  logic [InWidth-1:0]  s0_beat_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      unique case (axis)
        2'd0: begin
          {s0_major_q, s0_mb_q, s0_mc_q} <= {ga0, ga1, ga2};
          {s0_nb_q, s0_nc_q, s0_pos_q}   <= {in_neg[1], in_neg[2], !in_neg[0]};
        end
        2'd1: begin
          {s0_major_q, s0_mb_q, s0_mc_q} <= {ga1, ga2, ga0};
          {s0_nb_q, s0_nc_q, s0_pos_q}   <= {in_neg[2], in_neg[0], !in_neg[1]};
        end
        default: begin
          {s0_major_q, s0_mb_q, s0_mc_q} <= {ga2, ga0, ga1};
          {s0_nb_q, s0_nc_q, s0_pos_q}   <= {in_neg[0], in_neg[1], !in_neg[2]};
        end
      endcase
      s0_axis_q <= axis;
      s0_beat_q <= in_data_i;
    end
  end

  // ---- stage 1: q = g_a² ----
  logic                s1_valid_q, s1_zero_q;
  logic [G2W-1:0]      s1_q_q;
  logic [GW-1:0]       s1_mb_q, s1_mc_q;
  logic                s1_nb_q, s1_nc_q;
  logic [2:0]          s1_face_q;
  logic [InWidth-1:0]  s1_beat_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      s1_q_q    <= G2W'(s0_major_q) * G2W'(s0_major_q);
      s1_mb_q   <= s0_mb_q;
      s1_mc_q   <= s0_mc_q;
      s1_nb_q   <= s0_nb_q;
      s1_nc_q   <= s0_nc_q;
      s1_zero_q <= s0_major_q == '0;
      // face 2a + (g_a > 0)
      s1_face_q <= {s0_axis_q, s0_pos_q && s0_major_q != '0};
      s1_beat_q <= s0_beat_q;
    end
  end

  // ---- the rsqrt, everything else in its side band ----
  logic [R-1:0]        y;
  logic [KBits-1:0]    k;
  logic [RsSide-1:0]   rs_side;
  logic                r_valid, r_nb, r_nc, r_zero;
  logic [GW-1:0]       r_mb, r_mc;
  logic [2:0]          r_face;
  logic [InWidth-1:0]  r_beat;

  dmvr_rsqrt #(
    .QBits    (G2W),
    .SideWidth(RsSide)
  ) u_rsqrt (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .seed_we_i  (seed_we_i),
    .seed_addr_i(seed_addr_i),
    .seed_data_i(seed_data_i),
    .en_i       (en),
    .q_i        (s1_q_q),
    .side_i     ({s1_beat_q, s1_face_q, s1_mc_q, s1_mb_q, s1_zero_q, s1_nc_q, s1_nb_q,
                  s1_valid_q}),
    .y_o        (y),
    .k_o        (k),
    .side_o     (rs_side)
  );
  assign {r_beat, r_face, r_mc, r_mb, r_zero, r_nc, r_nb, r_valid} = rs_side;

  // ---- stage 2: P = |g_b|·y, |g_c|·y ----
  logic                s2_valid_q, s2_nb_q, s2_nc_q, s2_zero_q;
  logic [PW-1:0]       s2_pb_q, s2_pc_q;
  logic [KBits-1:0]    s2_k_q;
  logic [2:0]          s2_face_q;
  logic [InWidth-1:0]  s2_beat_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      s2_pb_q   <= PW'(r_mb) * PW'(y);
      s2_pc_q   <= PW'(r_mc) * PW'(y);
      s2_nb_q   <= r_nb;
      s2_nc_q   <= r_nc;
      s2_zero_q <= r_zero;
      s2_k_q    <= k;
      s2_face_q <= r_face;
      s2_beat_q <= r_beat;
    end
  end

  // ---- stage 3: |u|, |v| by the rounding shift s = R - NF + k ----
  logic [ShW-1:0] sh;
  assign sh = ShW'(R - NF) + ShW'(s2_k_q);

  // |asr_rnd(-g·y, s)| from P = |g|·y; ties round towards +infinity, so down in |u| for u <= 0.
  function automatic logic [SumW-1:0] rounded(logic [PW-1:0] p, logic g_neg, logic [ShW-1:0] s);
    logic [SumW-1:0] rnd;
    rnd = (s == '0) ? '0 : (SumW'(1) << (s - 1'b1)) - SumW'(!g_neg);
    rounded = (SumW'(p) + rnd) >> s;
  endfunction
  logic [SumW-1:0] ua_d, va_d;
  assign ua_d = rounded(s2_pb_q, s2_nb_q, sh);
  assign va_d = rounded(s2_pc_q, s2_nc_q, sh);
  logic unused_uv;
  assign unused_uv = ^{ua_d[SumW-1:NF+1], va_d[SumW-1:NF+1]};

  logic                s3_valid_q, s3_nb_q, s3_nc_q;
  logic [NF:0]         s3_ua_q, s3_va_q;
  logic [2:0]          s3_face_q;
  logic [InWidth-1:0]  s3_beat_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      s3_ua_q   <= ua_d[NF:0];
      s3_va_q   <= va_d[NF:0];
      s3_nb_q   <= s2_nb_q;
      s3_nc_q   <= s2_nc_q;
      s3_face_q <= s2_face_q;
      s3_beat_q <= s2_beat_q;
    end
  end

  // ---- stage 4: cell and fraction per axis, the four bank addresses ----
  // The cell of a face coordinate given as |u| and the sign of u (neg: u > 0 or 0).
  function automatic logic [M+NF:0] grid_cell(logic [NF:0] ua, logic pos);
    logic [NF:0]   t;
    logic [M+NF:0] x;
    if (ua >= FOne) begin
      x = pos ? (M + NF + 1)'(1) << (M + NF) : '0;
    end else begin
      t = pos ? FOne + ua : FOne - ua;  // 0 < t < 2^(NF+1)
      x = (M + NF + 1)'(t) << (M - 1);
    end
    // {i [M], fx [NF+1]}: x = 2^(M+NF) is i = 2^M - 1 with fx = 2^NF.
    grid_cell = x[M + NF] ? {M'((1 << M) - 1), FOne} : {x[NF +: M], 1'b0, x[NF-1:0]};
  endfunction

  logic [M-1:0] ci, cj;
  logic [NF:0]  fx, fy;
  assign {ci, fx} = grid_cell(s3_ua_q, s3_nb_q);
  assign {cj, fy} = grid_cell(s3_va_q, s3_nc_q);

  logic                s4_valid_q, s4_i0_q, s4_j0_q;
  logic [NF:0]         s4_fx_q, s4_fy_q;
  logic [InWidth-1:0]  s4_beat_q;

  // Bank (pi, pj) holds e(i + di, j + dj) for the di, dj of its parities: grid line
  // (i + (pi ^ i mod 2)) / 2 on x.
  for (genvar b = 0; b < 4; b++) begin : g_addr
    logic [M-1:0] ii, jj;
    assign ii = (ci >> 1) + (((b & 1) == 0 && ci[0]) ? M'(1) : M'(0));
    assign jj = (cj >> 1) + (((b & 2) == 0 && cj[0]) ? M'(1) : M'(0));
    always_ff @(posedge clk_i) begin
      if (en) rd_addr[b * BA +: BA] <= bank_address(s3_face_q, jj, ii);
    end
  end

  always_ff @(posedge clk_i) begin
    if (en) begin
      s4_i0_q   <= ci[0];
      s4_j0_q   <= cj[0];
      s4_fx_q   <= fx;
      s4_fy_q   <= fy;
      s4_beat_q <= s3_beat_q;
    end
  end

  // ---- stage 5: the map read (rd_diffuse, rd_specular) ----
  logic                s5_valid_q, s5_i0_q, s5_j0_q;
  logic [NF:0]         s5_fx_q, s5_fy_q;
  logic [InWidth-1:0]  s5_beat_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      s5_i0_q   <= s4_i0_q;
      s5_j0_q   <= s4_j0_q;
      s5_fx_q   <= s4_fx_q;
      s5_fy_q   <= s4_fy_q;
      s5_beat_q <= s4_beat_q;
    end
  end

  // ---- stage 6: the x blend of rows j and j + 1 ----
  // e(i + di, j + dj) is in bank ((i + di) mod 2) + 2·((j + dj) mod 2).
  function automatic logic [1:0] bank_of(logic i0, logic j0, logic di, logic dj);
    bank_of = {j0 ^ dj, i0 ^ di};
  endfunction

  // Rows (table t, j + dj) at [(2t + dj)·RowW +: RowW].
  logic [4*RowW-1:0] row_d;
  logic [NF:0]       gx, gy;  // 2^NF - fx, 2^NF - fy
  assign gx = FOne - s5_fx_q;
  assign gy = FOne - s6_fy_q;
  for (genvar dj = 0; dj < 2; dj++) begin : g_row
    logic [1:0] b0, b1;
    assign b0 = bank_of(s5_i0_q, s5_j0_q, 1'b0, dj[0]);
    assign b1 = bank_of(s5_i0_q, s5_j0_q, 1'b1, dj[0]);
    assign row_d[dj * RowW +: RowW] = RowW'(rd_diffuse[b0 * DW +: DW]) * RowW'(gx)
                                    + RowW'(rd_diffuse[b1 * DW +: DW]) * RowW'(s5_fx_q);
    assign row_d[(2 + dj) * RowW +: RowW] =
        RowW'(rd_specular[b0 * SW +: SW]) * RowW'(gx)
      + RowW'(rd_specular[b1 * SW +: SW]) * RowW'(s5_fx_q);
  end

  logic                s6_valid_q;
  logic [4*RowW-1:0]   s6_row_q;
  logic [NF:0]         s6_fy_q;
  logic [InWidth-1:0]  s6_beat_q;

  always_ff @(posedge clk_i) begin
    if (en) begin
      s6_row_q  <= row_d;
      s6_fy_q   <= s5_fy_q;
      s6_beat_q <= s5_beat_q;
    end
  end

  // ---- the y blend, into the output skid buffer ----
  // A convex combination of entries: each factor fits its entry's width.
  logic [BlendW-1:0] blend_dif, blend_spec;
  assign blend_dif  = BlendW'(s6_row_q[0 +: RowW]) * BlendW'(gy)
                    + BlendW'(s6_row_q[RowW +: RowW]) * BlendW'(s6_fy_q) + RndBlend;
  assign blend_spec = BlendW'(s6_row_q[2 * RowW +: RowW]) * BlendW'(gy)
                    + BlendW'(s6_row_q[3 * RowW +: RowW]) * BlendW'(s6_fy_q) + RndBlend;
  logic [OutWidth-1:0] out_d;
  assign out_d = {s6_beat_q, blend_spec[2 * NF +: SW], blend_dif[2 * NF +: DW]};
  logic unused_blend;
  assign unused_blend = ^{blend_dif[BlendW-1:2*NF+DW], blend_dif[2*NF-1:0],
                          blend_spec[BlendW-1:2*NF+SW], blend_spec[2*NF-1:0]};

  always_ff @(posedge clk_i) begin
    if (rst_i) begin
      s0_valid_q <= 1'b0;
      s1_valid_q <= 1'b0;
      s2_valid_q <= 1'b0;
      s3_valid_q <= 1'b0;
      s4_valid_q <= 1'b0;
      s5_valid_q <= 1'b0;
      s6_valid_q <= 1'b0;
    end else if (en) begin
      s0_valid_q <= in_valid_i;
      s1_valid_q <= s0_valid_q;
      s2_valid_q <= r_valid;
      s3_valid_q <= s2_valid_q;
      s4_valid_q <= s3_valid_q;
      s5_valid_q <= s4_valid_q;
      s6_valid_q <= s5_valid_q;
    end
  end

  dmvr_skid_buffer #(
    .Width(OutWidth)
  ) u_out (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .in_valid_i (s6_valid_q),
    .in_ready_o (skid_ready),
    .in_data_i  (out_d),
    .out_valid_o(out_valid_o),
    .out_ready_i(out_ready_i),
    .out_data_o (out_data_o)
  );

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  CoordinateRange: assert property (@(posedge clk_i) disable iff (rst_i)
                     s2_valid_q && !s2_zero_q |-> ua_d[SumW-1:NF+1] == '0
                                                  && va_d[SumW-1:NF+1] == '0);
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
