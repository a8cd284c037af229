// dmvr_rpu_pkg: the register map of the ray processing unit (docs/interfaces.md §8.9), the one
// definition the host side mirrors (sim/rpu/include/dmvr/rpu/registers.h, checked against these
// constants at start-up). Register r is 64 bits at word addresses 2r (bits 31:0) and 2r + 1
// (bits 63:32); a register narrower than 64 bits takes its low bits. Arrays of three (x, y, z)
// or eight (intervals) take consecutive registers.
`default_nettype none

package dmvr_rpu_pkg;
  localparam int unsigned REG_ADDR_BITS /*verilator public*/ = 8;   // word address
  localparam int unsigned REG_CONTROL /*verilator public*/ = 0;     // w: CONTROL_*; r: STATUS_*
  localparam int unsigned REG_WIDTH /*verilator public*/ = 1;
  localparam int unsigned REG_HEIGHT /*verilator public*/ = 2;
  localparam int unsigned REG_VOL_DIM /*verilator public*/ = 3;     // [3]
  localparam int unsigned REG_ORG_00 /*verilator public*/ = 6;      // [3]
  localparam int unsigned REG_ORG_DU /*verilator public*/ = 9;      // [3]
  localparam int unsigned REG_ORG_DV /*verilator public*/ = 12;     // [3]
  localparam int unsigned REG_DIR_00 /*verilator public*/ = 15;     // [3]
  localparam int unsigned REG_DIR_DU /*verilator public*/ = 18;     // [3]
  localparam int unsigned REG_DIR_DV /*verilator public*/ = 21;     // [3]
  localparam int unsigned REG_STEP_SCALE /*verilator public*/ = 24; // [3]
  localparam int unsigned REG_ERT /*verilator public*/ = 27;
  localparam int unsigned REG_MODE /*verilator public*/ = 28;       // MODE_* bits
  localparam int unsigned REG_LIGHT /*verilator public*/ = 29;      // [3]
  localparam int unsigned REG_HALF /*verilator public*/ = 32;       // [3]
  localparam int unsigned REG_KA /*verilator public*/ = 35;
  localparam int unsigned REG_KD /*verilator public*/ = 36;
  localparam int unsigned REG_KS /*verilator public*/ = 37;
  localparam int unsigned REG_GRAD_THRESH2 /*verilator public*/ = 38;
  localparam int unsigned REG_GMOD_LO /*verilator public*/ = 39;
  localparam int unsigned REG_GMOD_GAIN /*verilator public*/ = 40;
  localparam int unsigned REG_GMOD_SHIFT /*verilator public*/ = 41;
  localparam int unsigned REG_INTERVAL_COUNT /*verilator public*/ = 42;
  localparam int unsigned REG_INTERVAL_LO /*verilator public*/ = 43;   // [8]
  localparam int unsigned REG_INTERVAL_HI /*verilator public*/ = 51;   // [8]
  localparam int unsigned REG_INTERVAL_RGBA /*verilator public*/ = 59; // [8]
  localparam int unsigned REG_TABLE_DATA /*verilator public*/ = 67;   // the entry to write
  localparam int unsigned REG_TABLE_WRITE /*verilator public*/ = 68;  // w: index | table << 24
  localparam int unsigned REG_RAY_SLOTS /*verilator public*/ = 69;    // 1..RAY_SLOTS_MAX
  localparam int unsigned REG_RAY_GANG /*verilator public*/ = 70;     // 0 (none)..RAY_SLOTS
  localparam int unsigned REG_RAY_BURST /*verilator public*/ = 71;    // beats in a row, 0..255
  // Space leaping (docs/interfaces.md §11): sub-cubes of 2^L voxels, L = 1..DIM_BITS; 0 off.
  localparam int unsigned REG_SUBCUBE_LOG2 /*verilator public*/ = 72;
  // Read-only counters of the last (or running) frame, cleared by a start.
  localparam int unsigned REG_CYCLES /*verilator public*/ = 80;
  localparam int unsigned REG_SAMPLES /*verilator public*/ = 81;
  localparam int unsigned REG_RAYS /*verilator public*/ = 82;
  localparam int unsigned REG_TERMINATED /*verilator public*/ = 83;
  localparam int unsigned REG_DISCARDED /*verilator public*/ = 84;
  localparam int unsigned REG_PIXELS /*verilator public*/ = 85;
  localparam int unsigned REG_STALLS /*verilator public*/ = 86;    // [STREAMS], STREAM_* order
  // Rays whose samples have all been issued: the caster is on ray REG_ISSUED (py·width + px).
  localparam int unsigned REG_ISSUED /*verilator public*/ = 94;
  localparam int unsigned REG_IDLES /*verilator public*/ = 95;     // [STREAMS]: no beat offered
  localparam int unsigned REG_SKIPPED /*verilator public*/ = 103;  // samples leaped
  localparam int unsigned REG_EMPTY_SUBCUBES /*verilator public*/ = 104;  // in the frame's map
  localparam int unsigned REG_MAP_CYCLES /*verilator public*/ = 105;  // start -> caster start
  localparam int unsigned NUM_REGS /*verilator public*/ = 106;

  // dmvr_rpu's RaySlots by default: the most rays in flight (a power of 2).
  localparam int unsigned RAY_SLOTS_MAX /*verilator public*/ = 32;
  // Space leaping: a beat's count of samples leaped before it (so at most 2^LEAP_BITS - 1 in a
  // row, cpp_model's kLeapBits) and the occupancy map's entries (2^MAP_ADDR_BITS sub-cubes).
  localparam int unsigned LEAP_BITS /*verilator public*/ = 8;
  localparam int unsigned MAP_ADDR_BITS /*verilator public*/ = 12;

  // REG_MODE bits.
  localparam int unsigned MODE_MIP /*verilator public*/ = 0;
  localparam int unsigned MODE_SHADE /*verilator public*/ = 1;
  localparam int unsigned MODE_INTERVALS /*verilator public*/ = 2;
  localparam int unsigned MODE_GMOD /*verilator public*/ = 3;
  localparam int unsigned MODE_REFL_MAP /*verilator public*/ = 4;
  localparam int unsigned MODE_OCCUPANCY_ZERO /*verilator public*/ = 5;  // the '0' map

  // REG_CONTROL write bits.
  localparam int unsigned CONTROL_START /*verilator public*/ = 0;
  localparam int unsigned CONTROL_CLEAR_RANGES /*verilator public*/ = 1;  // before a download

  // REG_CONTROL read bits.
  localparam int unsigned STATUS_BUSY /*verilator public*/ = 0;
  localparam int unsigned STATUS_WRITE_WHILE_BUSY /*verilator public*/ = 1;  // sticky
  localparam int unsigned STATUS_BAD_START /*verilator public*/ = 2;
  localparam int unsigned STATUS_RANGES_BUSY /*verilator public*/ = 3;  // clearing the ranges

  // REG_TABLE_WRITE table numbers.
  localparam int unsigned TABLE_TF /*verilator public*/ = 0;
  localparam int unsigned TABLE_SPEC /*verilator public*/ = 1;
  localparam int unsigned TABLE_SEED /*verilator public*/ = 2;
  localparam int unsigned TABLE_REFL_DIFFUSE /*verilator public*/ = 3;
  localparam int unsigned TABLE_REFL_SPECULAR /*verilator public*/ = 4;
  localparam int unsigned TABLE_RANGES /*verilator public*/ = 5;  // a sub-cube's {hi, lo}

  // The streams whose stall cycles (valid and not ready) REG_STALLS counts, and idle cycles
  // (not valid, while busy) REG_IDLES, in order.
  localparam int unsigned STREAM_SAMPLE /*verilator public*/ = 0;      // caster -> addressing
  localparam int unsigned STREAM_MEM_REQ /*verilator public*/ = 1;     // addressing -> memory
  localparam int unsigned STREAM_VOXELS /*verilator public*/ = 2;      // addressing -> interp.
  localparam int unsigned STREAM_INTERP /*verilator public*/ = 3;      // interp. -> MIP
  localparam int unsigned STREAM_REDUCED /*verilator public*/ = 4;     // MIP -> classification
  localparam int unsigned STREAM_CLASSIFIED /*verilator public*/ = 5;  // -> shading
  localparam int unsigned STREAM_SHADED /*verilator public*/ = 6;      // -> compositing
  localparam int unsigned STREAM_PIXEL /*verilator public*/ = 7;       // frame out
  localparam int unsigned STREAMS /*verilator public*/ = 8;
endpackage

`default_nettype wire
