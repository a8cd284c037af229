// dmvr_fixed_pkg: the one RTL definition of every fixed-point width (defaults) and of the
// rounding and saturating operations. Notation sW.F / uW.F: W bits in all, F fraction bits.
//   Model: cpp_model/include/dmvr/formats.h (widths), cpp_model/include/dmvr/fixed_ops.h (ops)
//   Test : tests/unit/fixed/test_dmvr_fixed_pkg.cpp (constants and ops, every configuration)
// Other configurations (hdl/configs/NAME.json) are generated from this file into the build
// tree by cmake/DmvrConfigs.cmake, which replaces the value of each width below: keep one
// width per line in the form `localparam int unsigned NAME /*verilator public*/ = VALUE;`.
// docs/interfaces.md §7 says what each width applies to.
`default_nettype none

package dmvr_fixed_pkg;

  localparam int unsigned DIM_BITS /*verilator public*/ = 10;
  localparam int unsigned POS_INT /*verilator public*/ = 12;
  localparam int unsigned POS_FRAC /*verilator public*/ = 20;
  localparam int unsigned WEIGHT_BITS /*verilator public*/ = 8;
  localparam int unsigned DENSITY_BITS /*verilator public*/ = 8;
  localparam int unsigned GRADIENT_BITS /*verilator public*/ = 8;
  localparam int unsigned COLOR_BITS /*verilator public*/ = 8;
  localparam int unsigned ALPHA_BITS /*verilator public*/ = 12;
  localparam int unsigned ACCUM_BITS /*verilator public*/ = 16;
  localparam int unsigned DIR_FRAC /*verilator public*/ = 22;
  localparam int unsigned RSQRT_FRAC /*verilator public*/ = 28;
  localparam int unsigned RSQRT_SEED_BITS /*verilator public*/ = 8;
  localparam int unsigned NEWTON_STEPS /*verilator public*/ = 2;
  localparam int unsigned NORMAL_FRAC /*verilator public*/ = 14;
  localparam int unsigned SPEC_INDEX_BITS /*verilator public*/ = 8;
  localparam int unsigned TF_FRAC_BITS /*verilator public*/ = 8;
  localparam int unsigned REFL_FACE_BITS /*verilator public*/ = 5;

  // The operations work on 64-bit signed values; their C++ twins (same names) state the
  // operand ranges in which neither side overflows. Shift amounts are constants where the
  // hardware uses them, so synthesis folds the shifters away.

  // Arithmetic shift right by sh, rounding half up: floor(x / 2^sh + 1/2).
  function automatic logic signed [63:0] asr_rnd(input logic signed [63:0] x,
                                                 input int unsigned sh);
    if (sh == 0) asr_rnd = x;
    else asr_rnd = (x + (64'sd1 <<< (sh - 1))) >>> sh;
  endfunction

  // Arithmetic shift right by sh, truncating towards minus infinity: floor(x / 2^sh).
  function automatic logic signed [63:0] asr_trn(input logic signed [63:0] x,
                                                 input int unsigned sh);
    asr_trn = x >>> sh;
  endfunction

  // Clamp to the unsigned range of `bits` bits: [0, 2^bits - 1].
  function automatic logic signed [63:0] sat_u(input logic signed [63:0] x,
                                               input int unsigned bits);
    logic signed [63:0] hi;
    hi = (64'sd1 <<< bits) - 64'sd1;
    if (x < 64'sd0) sat_u = 64'sd0;
    else if (x > hi) sat_u = hi;
    else sat_u = x;
  endfunction

  // Clamp to the signed range of `bits` bits: [-2^(bits-1), 2^(bits-1) - 1].
  function automatic logic signed [63:0] sat_s(input logic signed [63:0] x,
                                               input int unsigned bits);
    logic signed [63:0] hi;
    hi = (64'sd1 <<< (bits - 1)) - 64'sd1;
    if (x < -hi - 64'sd1) sat_s = -hi - 64'sd1;
    else if (x > hi) sat_s = hi;
    else sat_s = x;
  endfunction

  // Product shifted right by sh with rounding half up.
  function automatic logic signed [63:0] mul_rnd(input logic signed [63:0] a,
                                                 input logic signed [63:0] b,
                                                 input int unsigned sh);
    mul_rnd = asr_rnd(a * b, sh);
  endfunction

  // mul_rnd, then clamped to `bits` unsigned bits.
  function automatic logic signed [63:0] mul_rnd_sat_u(input logic signed [63:0] a,
                                                       input logic signed [63:0] b,
                                                       input int unsigned sh,
                                                       input int unsigned bits);
    mul_rnd_sat_u = sat_u(mul_rnd(a, b, sh), bits);
  endfunction

endpackage

`default_nettype wire
