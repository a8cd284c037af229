// dmvr_shade: the RPU's shading: reflectance map (with REFL_MAP), surface normal, illumination
// and combiner in one stream, from the `classified` beat to the `shaded` beat.
//   Latency   : dmvr_surface_normal + dmvr_illuminate + dmvr_combine = (4 + 3 + 3·NEWTON_STEPS)
//               + 4 + 3 cycles in -> out: 20 by default, 17 in narrow; with REFL_MAP
//               dmvr_reflectance_map's 8 + 3 + 3·NEWTON_STEPS more (37, 31); one beat per cycle
//   Interfaces: in_* the `classified` beat (valid/ready), out_* the `shaded` beat (valid/ready),
//               frame registers, host write ports of SPEC, SEED and the reflectance map
//   Model     : cpp_model/src/fixed/pipeline.cpp render_ray_fixed(): dmvr::surface_normal(),
//               dmvr::modulate_opacity(), dmvr::illuminate() or dmvr::illuminate_mapped(),
//               dmvr::combine()   (bit-exact)
//   Test      : tests/unit/raycast/test_dmvr_shade.cpp
// Purpose: docs/interfaces.md §8.5 (modulation), §8.6 and the streams of §8.8, with
//   C = COLOR_BITS, A = ALPHA_BITS, G = GRADIENT_BITS, W = WEIGHT_BITS, NF = NORMAL_FRAC,
//   P = SPEC_INDEX_BITS, R = RSQRT_FRAC, S = RSQRT_SEED_BITS, GW = G + W,
//   ctl = {ray[RayBits], empty, last, first} (bit 0 first).
//   in_data_i, LSB first: rgba[3(C+1) + (A+1)] (r, g, b u(C+1).C, a u(A+1).A: the TF entry),
//   gradient[3 x GW] (x, y, z, s(GW).W), ctl[3 + RayBits].
//   out_data_o, LSB first: colour[3 x (C+1)] (r, g, b), alpha[A+1] (after modulation),
//   ctl[3 + RayBits] (unchanged).
//   Per beat, as pipeline.cpp: normal = surface_normal(gradient); alpha =
//   modulate_opacity(a, |g|) (a itself without GMOD); colour = illuminate(rgb, normal), or with
//   REFL_MAP illuminate_mapped(rgb, gradient) (the TF colour without SHADE). The hardware
//   computes every beat; where the model skips shading (a = 0, or alpha = 0 after modulation)
//   the alpha is 0 here too and the colour is don't care; an `empty` beat's colour and alpha are
//   don't care.
//   Frame registers (constant during a frame): shade_i, gmod_i, refl_map_i (SHADE, GMOD,
//   REFL_MAP; all 0 in MIP mode), light_i, half_i [3 x (NF+2)], ka_i, kd_i, ks_i [NF+1],
//   grad_thresh2_i [64], gmod_lo_i [GW+3], gmod_gain_i [20], gmod_shift_i [6] (§8.1).
//   Tables (one entry per edge, between frames): spec_* SPEC[2^P + 1] (dmvr_illuminate), seed_*
//   SEED[3·2^(S-2)] (every dmvr_rsqrt), refl_* REFL_DIFFUSE / REFL_SPECULAR (refl_sel_i 0 / 1)
//   at refl_addr_i [21] = i | j << 9 | face << 18, refl_data_i [NF+2] (dmvr_reflectance_map).
// REFL_MAP selects the stream's path: through dmvr_reflectance_map before the surface normal
//   unit, or past it with factors 0 (don't care without REFL_MAP), so that frames without the
//   map keep the shorter latency (the early-ray-termination loop's length). The select is a
//   frame register: it changes only while the pipeline is empty.
// Flow control: units in a row, each with its own output skid buffer, so out_valid_o and
//   out_data_o come from flops, and in_ready_o from a flop through the path select.
`default_nettype none

module dmvr_shade #(
  parameter  int unsigned RayBits      = 8,
  parameter  bit          ReflBlockRam = 1'b1,  // dmvr_reflectance_map's BlockRam
  // Derived, do not override: the stream widths.
  localparam int unsigned C            = dmvr_fixed_pkg::COLOR_BITS,
  localparam int unsigned A            = dmvr_fixed_pkg::ALPHA_BITS,
  localparam int unsigned G            = dmvr_fixed_pkg::GRADIENT_BITS,
  localparam int unsigned W            = dmvr_fixed_pkg::WEIGHT_BITS,
  localparam int unsigned NF           = dmvr_fixed_pkg::NORMAL_FRAC,
  localparam int unsigned P            = dmvr_fixed_pkg::SPEC_INDEX_BITS,
  localparam int unsigned R            = dmvr_fixed_pkg::RSQRT_FRAC,
  localparam int unsigned S            = dmvr_fixed_pkg::RSQRT_SEED_BITS,
  localparam int unsigned GW           = G + W,
  localparam int unsigned CtlWidth     = 3 + RayBits,
  localparam int unsigned RgbaW        = 3 * (C + 1) + (A + 1),
  localparam int unsigned VecW         = 3 * (NF + 2),
  localparam int unsigned SeedAddrBits = $clog2(3 << (S - 2)),
  localparam int unsigned InWidth      = RgbaW + 3 * GW + CtlWidth,
  localparam int unsigned OutWidth     = RgbaW + CtlWidth
) (
  input  logic                    clk_i,
  input  logic                    rst_i,

  input  logic                    shade_i,
  input  logic                    gmod_i,
  input  logic                    refl_map_i,
  input  logic [VecW-1:0]         light_i,
  input  logic [VecW-1:0]         half_i,
  input  logic [NF:0]             ka_i,
  input  logic [NF:0]             kd_i,
  input  logic [NF:0]             ks_i,
  input  logic [63:0]             grad_thresh2_i,
  input  logic [GW+2:0]           gmod_lo_i,
  input  logic [19:0]             gmod_gain_i,
  input  logic [5:0]              gmod_shift_i,

  input  logic                    spec_we_i,
  input  logic [P:0]              spec_addr_i,
  input  logic [NF:0]             spec_data_i,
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

  if (RayBits < 1) begin : g_bad_ray_bits
    $error("dmvr_shade: RayBits must be at least 1");
  end

  localparam int unsigned ColW  = 3 * (C + 1);
  localparam int unsigned FacW  = (NF + 2) + (NF + 1);  // the map's diffuse and specular
  localparam int unsigned MagW  = GW + 1;
  localparam int unsigned G2W   = 2 * GW;
  // Side bands: through the reflectance map the TF entry and ctl; through the surface normal
  // unit the factors, the TF entry and ctl; through illumination the TF alpha, |g| and ctl,
  // which is the order dmvr_combine takes after the colour.
  localparam int unsigned MSide = RgbaW + CtlWidth;
  localparam int unsigned MOutW = FacW + 3 * GW + MSide;
  localparam int unsigned NSide = FacW + RgbaW + CtlWidth;
  localparam int unsigned ISide = (A + 1) + MagW + CtlWidth;
  localparam int unsigned NOutW = G2W + VecW + MagW + NSide;
  localparam int unsigned IInW  = ColW + G2W + VecW + FacW + ISide;
  localparam int unsigned IOutW = ColW + ISide;

  logic [RgbaW-1:0]    in_rgba;
  logic [3*GW-1:0]     in_grad;
  logic [CtlWidth-1:0] in_ctl;
  assign in_rgba = in_data_i[0 +: RgbaW];
  assign in_grad = in_data_i[RgbaW +: 3 * GW];
  assign in_ctl  = in_data_i[RgbaW + 3 * GW +: CtlWidth];

  // ---- reflectance map, or past it ----
  logic             map_in_ready, m2n_valid, m2n_ready;
  logic [MOutW-1:0] m2n_data;

  dmvr_reflectance_map #(
    .SideWidth(MSide),
    .BlockRam (ReflBlockRam)
  ) u_map (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .seed_we_i  (seed_we_i),
    .seed_addr_i(seed_addr_i),
    .seed_data_i(seed_data_i),
    .refl_we_i  (refl_we_i),
    .refl_sel_i (refl_sel_i),
    .refl_addr_i(refl_addr_i),
    .refl_data_i(refl_data_i),
    .in_valid_i (in_valid_i && refl_map_i),
    .in_ready_o (map_in_ready),
    .in_data_i  ({in_ctl, in_rgba, in_grad}),
    .out_valid_o(m2n_valid),
    .out_ready_i(m2n_ready && refl_map_i),
    .out_data_o (m2n_data)
  );

  logic             n_in_valid, n_in_ready;
  logic [FacW-1:0]  m_fac;
  logic [3*GW-1:0]  m_grad;
  logic [MSide-1:0] m_side;
  assign {m_side, m_grad, m_fac} = refl_map_i ? m2n_data : {in_ctl, in_rgba, in_grad, FacW'(0)};
  assign n_in_valid = refl_map_i ? m2n_valid : in_valid_i;
  assign m2n_ready  = n_in_ready;
  assign in_ready_o = refl_map_i ? map_in_ready : n_in_ready;

  // ---- surface normal ----
  logic             n2i_valid, n2i_ready;
  logic [NOutW-1:0] n2i_data;

  dmvr_surface_normal #(
    .SideWidth(NSide)
  ) u_normal (
    .clk_i      (clk_i),
    .rst_i      (rst_i),
    .seed_we_i  (seed_we_i),
    .seed_addr_i(seed_addr_i),
    .seed_data_i(seed_data_i),
    .in_valid_i (n_in_valid),
    .in_ready_o (n_in_ready),
    .in_data_i  ({m_side, m_fac, m_grad}),
    .out_valid_o(n2i_valid),
    .out_ready_i(n2i_ready),
    .out_data_o (n2i_data)
  );

  logic [G2W-1:0]      n_g2;
  logic [VecW-1:0]     n_n;
  logic [MagW-1:0]     n_mag;
  logic [FacW-1:0]     n_fac;
  logic [RgbaW-1:0]    n_rgba;
  logic [CtlWidth-1:0] n_ctl;
  assign {n_ctl, n_rgba, n_fac, n_mag, n_n, n_g2} = n2i_data;

  // ---- illumination ----
  logic             i2c_valid, i2c_ready;
  logic [IOutW-1:0] i2c_data;
  logic [IInW-1:0]  n2i_illum;
  assign n2i_illum = {n_ctl, n_mag, n_rgba[ColW +: A + 1], n_fac, n_n, n_g2, n_rgba[0 +: ColW]};

  dmvr_illuminate #(
    .SideWidth(ISide)
  ) u_illuminate (
    .clk_i         (clk_i),
    .rst_i         (rst_i),
    .shade_i       (shade_i),
    .refl_map_i    (refl_map_i),
    .light_i       (light_i),
    .half_i        (half_i),
    .ka_i          (ka_i),
    .kd_i          (kd_i),
    .ks_i          (ks_i),
    .grad_thresh2_i(grad_thresh2_i),
    .spec_we_i     (spec_we_i),
    .spec_addr_i   (spec_addr_i),
    .spec_data_i   (spec_data_i),
    .in_valid_i    (n2i_valid),
    .in_ready_o    (n2i_ready),
    .in_data_i     (n2i_illum),
    .out_valid_o   (i2c_valid),
    .out_ready_i   (i2c_ready),
    .out_data_o    (i2c_data)
  );

  // ---- combiner: i2c_data is colour, alpha, |g|, ctl, LSB first: dmvr_combine's input ----
  dmvr_combine #(
    .RayBits(RayBits)
  ) u_combine (
    .clk_i       (clk_i),
    .rst_i       (rst_i),
    .gmod_i      (gmod_i),
    .gmod_lo_i   (gmod_lo_i),
    .gmod_gain_i (gmod_gain_i),
    .gmod_shift_i(gmod_shift_i),
    .in_valid_i  (i2c_valid),
    .in_ready_o  (i2c_ready),
    .in_data_i   (i2c_data),
    .out_valid_o (out_valid_o),
    .out_ready_i (out_ready_i),
    .out_data_o  (out_data_o)
  );

`ifndef SYNTHESIS
  InHold: assert property (@(posedge clk_i) disable iff (rst_i)
            in_valid_i && !in_ready_o |=> in_valid_i && $stable(in_data_i));
  // The unit's promise to its sink.
  OutHold: assert property (@(posedge clk_i) disable iff (rst_i)
             out_valid_o && !out_ready_i |=> out_valid_o && $stable(out_data_o));
`endif

endmodule

`default_nettype wire
