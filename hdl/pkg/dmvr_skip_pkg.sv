// dmvr_skip_pkg: the sub-cube grid of space leaping as the hardware addresses it
// (docs/interfaces.md §11): a sub-cube's entry in the range and occupancy RAMs is its
// coordinates packed, x in the low bits, each field as wide as that axis's sub-cube count needs.
// Widths are those of the largest configuration (DIM_BITS up to 12, cpp_model's formats.h):
// Yosys 0.23 cannot read a package constant from another package.
`default_nettype none

package dmvr_skip_pkg;
  localparam int unsigned NB = 12;              // the largest DIM_BITS
  localparam int unsigned LW = $clog2(NB + 1);  // a sub-cube size's log2, 1..DIM_BITS

  // The width of a sub-cube coordinate on an axis of n voxels (1..2^DIM_BITS) at sub-cube size 2^l:
  // bitlen((n - 1) >> l), 0 when the axis has one sub-cube.
  function automatic logic [LW-1:0] field_bits(input logic [NB:0] n, input logic [LW-1:0] l);
    logic [NB:0] top;
    top = (n - (NB + 1)'(1)) >> l;
    field_bits = '0;
    for (int unsigned i = 0; i <= NB; i++) begin
      if (top[i]) field_bits = LW'(i + 1);
    end
  endfunction

  // The entry of sub-cube (cx, cy, cz): cx | cy << bx | cz << (bx + by).
  function automatic logic [3*NB-1:0] entry(input logic [NB-1:0] cx, input logic [NB-1:0] cy,
                                            input logic [NB-1:0] cz, input logic [LW-1:0] bx,
                                            input logic [LW-1:0] by);
    entry = (3 * NB)'(cx) | ((3 * NB)'(cy) << bx) |
            ((3 * NB)'(cz) << ((LW + 1)'(bx) + (LW + 1)'(by)));
  endfunction
endpackage

`default_nettype wire
