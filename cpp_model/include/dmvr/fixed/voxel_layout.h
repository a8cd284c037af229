// dmvr::VoxelLayout: where every voxel word lives in the voxel memory, for the organisations of
// chapter 5 (DESIGN §3; binding description in docs/interfaces.md §10). The model of the
// memory system's address mapping: the RTL's cubic addressing and lane permutation are checked
// against it, the download path writes the words for_each_word() lists, and the studies count
// rows and banks with it.
//
// The stored volume has one more voxel per axis than the data set, a copy of the last one
// (voxel n equals voxel n - 1): the memory port's neighbours are clamped to n - 1
// (min(base + d, n - 1), §8.8), and with the copy every neighbour of a base in [0, n - 1] is a
// plain word base + d, so the eight neighbours of a sample never need one memory twice.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dmvr/fixed/frame_registers.h"
#include "dmvr/fixed/pipeline.h"

namespace dmvr {

enum class MemoryOrganisation {
  Cubic8,   // memory (x&1) | (y&1)<<1 | (z&1)<<2, one 32-bit voxel per word
  Dimm4,    // DIMM (y&1) | (z&1)<<1, a 64-bit word at x holding v(x) (low) and v(x+1) (high)
  Cubic64,  // memory (x&3) | (y&3)<<2 | (z&3)<<4, one 32-bit voxel per word
  Linear,   // the baseline: word i = x + X·(y + Y·z) in memory i mod 8, at i div 8; a
            // sample's eight words may fall in one memory more than once
};

// How the blocks of a memory (one block = one SDRAM row of words) map to its banks.
enum class BankMap {
  Linear,  // block index i (x fastest): bank i mod banks, row i div banks
  Xy,      // bank (bx&1) | (by&1)<<1 (4 banks): the blocks beside one in x and y are in others
};

std::string to_string(MemoryOrganisation organisation);
std::string to_string(BankMap bank_map);

struct VoxelLayoutConfig {
  MemoryOrganisation organisation = MemoryOrganisation::Cubic8;
  BankMap bank_map = BankMap::Linear;
  unsigned banks = 4;        // of each memory's SDRAM, a power of two
  unsigned rows = 4096;      // per bank
  unsigned columns = 512;    // words per row: 8, 64 or 512, a block of 2x2x2, 4x4x4 or 8x8x8
};

struct WordLocation {
  unsigned memory = 0, bank = 0, row = 0, column = 0;
  bool operator==(const WordLocation&) const = default;
};

class VoxelLayout {
 public:
  // Throws dmvr::Error when the volume does not fit the memories' rows, naming both.
  VoxelLayout(const VoxelLayoutConfig& config, const Vec3i& dims);

  unsigned memories() const;
  unsigned word_bits() const;  // 64 for Dimm4, else 32
  // Memory-local word grid (x, y, z) of every memory, and the rows per bank it takes.
  const Vec3i& local_dims() const { return local_dims_; }
  const Vec3i& blocks() const { return blocks_; }  // per axis, of the local grid (not linear)
  unsigned rows_used() const { return rows_used_; }

  // The word at stored coordinates s, 0 <= s <= n per axis (Dimm4: x < n, the word holds s
  // and s + x̂).
  WordLocation locate(const Vec3i& s) const;

  // What a sample with base voxel `base` (0 <= base < n) reads: the words, and per neighbour
  // d = dx + 2·dy + 4·dz the word that holds it and its half (Dimm4: dx; else 0).
  struct Neighbourhood {
    std::vector<WordLocation> words;
    std::array<std::uint8_t, 8> word_of{}, half_of{};
  };
  Neighbourhood neighbourhood(const Vec3i& base) const;

  // Every word of the memory image of `volume` (its dims are the layout's), once each.
  void for_each_word(const VoxelMemory& volume,
                     const std::function<void(const WordLocation&, std::uint64_t)>& f) const;

 private:
  Vec3i local_of(const Vec3i& s, unsigned* memory) const;

  VoxelLayoutConfig config_;
  Vec3i dims_;
  Vec3i local_dims_{};
  unsigned block_edge_ = 0;
  Vec3i blocks_{};  // per axis, blocks of the local grid
  unsigned rows_used_ = 0;
};

}  // namespace dmvr
