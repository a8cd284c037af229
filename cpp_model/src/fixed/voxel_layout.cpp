// The organisations of voxel_layout.h. Integers only, and every division is by a power of two
// (a shift), as in the hardware's address unit.
#include "dmvr/fixed/voxel_layout.h"

#include <algorithm>

#include "dmvr/error.h"

namespace dmvr {

namespace {

unsigned log2_exact(unsigned v) {
  unsigned k = 0;
  while ((1u << k) < v) ++k;
  return k;
}

bool is_power_of_two(unsigned v) { return v != 0 && (v & (v - 1)) == 0; }

// ceil(v / 2^k)
int64_t shift_up(int64_t v, unsigned k) { return (v + (int64_t{1} << k) - 1) >> k; }

std::string dims_text(const Vec3i& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

std::string to_string(MemoryOrganisation organisation) {
  switch (organisation) {
    case MemoryOrganisation::Cubic8: return "cubic8";
    case MemoryOrganisation::Dimm4: return "dimm4";
    case MemoryOrganisation::Cubic64: return "cubic64";
    case MemoryOrganisation::Linear: return "linear";
  }
  return "?";
}

std::string to_string(BankMap bank_map) {
  return bank_map == BankMap::Linear ? "linear" : "xy";
}

VoxelLayout::VoxelLayout(const VoxelLayoutConfig& config, const Vec3i& dims)
    : config_(config), dims_(dims) {
  const unsigned c = config_.columns;
  if (c != 8 && c != 64 && c != 512) {
    throw Error("voxel layout: " + std::to_string(c) + " columns per row; 8, 64 or 512");
  }
  if (!is_power_of_two(config_.banks) ||
      (config_.bank_map == BankMap::Xy && config_.banks != 4)) {
    throw Error("voxel layout: " + std::to_string(config_.banks) +
                " banks; a power of two, 4 for the xy bank map");
  }
  for (const int64_t n : dims_) {
    if (n < 1) throw Error("voxel layout: volume " + dims_text(dims_) + " is empty");
  }
  block_edge_ = c == 8 ? 1 : c == 64 ? 2 : 3;  // log2 of the block's edge
  // Stored coordinates run to n (the copied border); a memory takes every 2nd or 4th of them.
  switch (config_.organisation) {
    case MemoryOrganisation::Cubic8:
      for (int a = 0; a < 3; ++a) local_dims_[a] = shift_up(dims_[a] + 1, 1);
      break;
    case MemoryOrganisation::Cubic64:
      for (int a = 0; a < 3; ++a) local_dims_[a] = shift_up(dims_[a] + 1, 2);
      break;
    case MemoryOrganisation::Dimm4:
      local_dims_ = {dims_[0], shift_up(dims_[1] + 1, 1), shift_up(dims_[2] + 1, 1)};
      break;
    case MemoryOrganisation::Linear:
      local_dims_ = {dims_[0] + 1, dims_[1] + 1, dims_[2] + 1};
      break;
  }
  int64_t rows = 0;
  if (config_.organisation == MemoryOrganisation::Linear) {
    const int64_t words = shift_up(local_dims_[0] * local_dims_[1] * local_dims_[2], 3);
    rows = shift_up(shift_up(words, log2_exact(c)), log2_exact(config_.banks));
  } else {
    for (int a = 0; a < 3; ++a) blocks_[a] = shift_up(local_dims_[a], block_edge_);
    rows = config_.bank_map == BankMap::Linear
               ? shift_up(blocks_[0] * blocks_[1] * blocks_[2], log2_exact(config_.banks))
               : shift_up(blocks_[0], 1) * shift_up(blocks_[1], 1) * blocks_[2];
  }
  if (rows > static_cast<int64_t>(config_.rows)) {
    throw Error("voxel layout: volume " + dims_text(dims_) + " in " +
                to_string(config_.organisation) + " needs " + std::to_string(rows) +
                " rows per bank, the memory has " + std::to_string(config_.rows));
  }
  rows_used_ = static_cast<unsigned>(rows);
}

unsigned VoxelLayout::memories() const {
  switch (config_.organisation) {
    case MemoryOrganisation::Cubic8: return 8;
    case MemoryOrganisation::Dimm4: return 4;
    case MemoryOrganisation::Cubic64: return 64;
    case MemoryOrganisation::Linear: return 8;
  }
  return 0;
}

unsigned VoxelLayout::word_bits() const {
  return config_.organisation == MemoryOrganisation::Dimm4 ? 64 : 32;
}

Vec3i VoxelLayout::local_of(const Vec3i& s, unsigned* memory) const {
  switch (config_.organisation) {
    case MemoryOrganisation::Cubic8:
      *memory = static_cast<unsigned>((s[0] & 1) | (s[1] & 1) << 1 | (s[2] & 1) << 2);
      return {s[0] >> 1, s[1] >> 1, s[2] >> 1};
    case MemoryOrganisation::Cubic64:
      *memory = static_cast<unsigned>((s[0] & 3) | (s[1] & 3) << 2 | (s[2] & 3) << 4);
      return {s[0] >> 2, s[1] >> 2, s[2] >> 2};
    case MemoryOrganisation::Dimm4:
      *memory = static_cast<unsigned>((s[1] & 1) | (s[2] & 1) << 1);
      return {s[0], s[1] >> 1, s[2] >> 1};
    case MemoryOrganisation::Linear:
      break;
  }
  *memory = 0;
  return s;
}

WordLocation VoxelLayout::locate(const Vec3i& s) const {
  WordLocation w;
  const Vec3i l = local_of(s, &w.memory);
  const unsigned column_bits = log2_exact(config_.columns);
  const unsigned bank_bits = log2_exact(config_.banks);
  if (config_.organisation == MemoryOrganisation::Linear) {
    const int64_t index = l[0] + local_dims_[0] * (l[1] + local_dims_[1] * l[2]);
    w.memory = static_cast<unsigned>(index & 7);
    const int64_t local = index >> 3, chunk = local >> column_bits;
    w.column = static_cast<unsigned>(local & (config_.columns - 1));
    w.bank = static_cast<unsigned>(chunk & (config_.banks - 1));
    w.row = static_cast<unsigned>(chunk >> bank_bits);
    return w;
  }
  const int64_t edge_mask = (int64_t{1} << block_edge_) - 1;
  Vec3i b;
  for (int a = 0; a < 3; ++a) b[a] = l[a] >> block_edge_;
  w.column = static_cast<unsigned>((l[0] & edge_mask) | (l[1] & edge_mask) << block_edge_ |
                                   (l[2] & edge_mask) << (2 * block_edge_));
  if (config_.bank_map == BankMap::Linear) {
    const int64_t block = b[0] + blocks_[0] * (b[1] + blocks_[1] * b[2]);
    w.bank = static_cast<unsigned>(block & (config_.banks - 1));
    w.row = static_cast<unsigned>(block >> bank_bits);
  } else {
    w.bank = static_cast<unsigned>((b[0] & 1) | (b[1] & 1) << 1);
    const int64_t half_x = shift_up(blocks_[0], 1), half_y = shift_up(blocks_[1], 1);
    w.row = static_cast<unsigned>((b[0] >> 1) + half_x * ((b[1] >> 1) + half_y * b[2]));
  }
  return w;
}

VoxelLayout::Neighbourhood VoxelLayout::neighbourhood(const Vec3i& base) const {
  Neighbourhood n;
  if (config_.organisation == MemoryOrganisation::Dimm4) {
    for (int d = 0; d < 4; ++d) {  // d = dy + 2·dz: one 64-bit word per DIMM
      n.words.push_back(locate({base[0], base[1] + (d & 1), base[2] + (d >> 1)}));
    }
    for (int d = 0; d < 8; ++d) {
      n.word_of[d] = static_cast<std::uint8_t>(d >> 1);
      n.half_of[d] = static_cast<std::uint8_t>(d & 1);
    }
    return n;
  }
  for (int d = 0; d < 8; ++d) {
    n.words.push_back(locate({base[0] + (d & 1), base[1] + ((d >> 1) & 1), base[2] + (d >> 2)}));
    n.word_of[d] = static_cast<std::uint8_t>(d);
  }
  return n;
}

void VoxelLayout::for_each_word(
    const VoxelMemory& volume,
    const std::function<void(const WordLocation&, std::uint64_t)>& f) const {
  if (volume.dims != dims_) {
    throw Error("voxel layout: a volume of " + dims_text(volume.dims) + " in a layout for " +
                dims_text(dims_));
  }
  const auto value = [&](int64_t x, int64_t y, int64_t z) -> std::uint64_t {
    return volume.read({std::min(x, dims_[0] - 1), std::min(y, dims_[1] - 1),
                        std::min(z, dims_[2] - 1)});
  };
  const bool pairs = config_.organisation == MemoryOrganisation::Dimm4;
  const int64_t x_end = pairs ? dims_[0] : dims_[0] + 1;
  for (int64_t z = 0; z <= dims_[2]; ++z) {
    for (int64_t y = 0; y <= dims_[1]; ++y) {
      for (int64_t x = 0; x < x_end; ++x) {
        const std::uint64_t word =
            pairs ? value(x, y, z) | value(x + 1, y, z) << 32 : value(x, y, z);
        f(locate({x, y, z}), word);
      }
    }
  }
}

}  // namespace dmvr
