// The voxel memory organisations (cpp_model/include/dmvr/fixed/voxel_layout.h): every word of
// the memory image has its own location; a sample's words come from distinct memories (one
// read per memory in cubic8, dimm4 and cubic64); and the words a sample reads, taken apart by
// word_of and half_of, are exactly the memory port's eight neighbours (the clamped ones
// included) at every base of small odd and even volumes; capacity is checked.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "dmvr/error.h"
#include "dmvr/fixed/sample_address.h"
#include "dmvr/fixed/voxel_layout.h"

namespace {

using dmvr::BankMap;
using dmvr::MemoryOrganisation;
using dmvr::Vec3i;
using dmvr::VoxelLayout;
using dmvr::VoxelLayoutConfig;
using dmvr::WordLocation;

using Key = std::tuple<unsigned, unsigned, unsigned, unsigned>;
Key key(const WordLocation& w) { return {w.memory, w.bank, w.row, w.column}; }

struct LayoutCase {
  MemoryOrganisation organisation;
  BankMap bank_map;
  unsigned columns;
};

class VoxelLayoutTest : public testing::TestWithParam<LayoutCase> {};

TEST_P(VoxelLayoutTest, ImageIsOneToOneAndSamplesReadTheirNeighbours) {
  const LayoutCase& c = GetParam();
  for (const Vec3i dims : {Vec3i{1, 1, 1}, Vec3i{2, 3, 1}, Vec3i{5, 7, 3}, Vec3i{8, 8, 8},
                           Vec3i{17, 9, 12}}) {
    SCOPED_TRACE(testing::Message() << dims[0] << "x" << dims[1] << "x" << dims[2]);
    std::vector<uint32_t> words(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
    for (std::size_t i = 0; i < words.size(); ++i) {
      words[i] = static_cast<uint32_t>(i * 2654435761u + 1);  // distinct per voxel
    }
    const dmvr::VoxelMemory volume{dims, &words};
    VoxelLayoutConfig config;
    config.organisation = c.organisation;
    config.bank_map = c.bank_map;
    config.columns = c.columns;
    config.rows = 4096;
    const VoxelLayout layout(config, dims);
    std::map<Key, uint64_t> image;
    unsigned max_row = 0;
    layout.for_each_word(volume, [&](const WordLocation& w, uint64_t value) {
      ASSERT_LT(w.memory, layout.memories());
      ASSERT_LT(w.bank, config.banks);
      ASSERT_LT(w.column, config.columns);
      max_row = std::max(max_row, w.row);
      ASSERT_TRUE(image.emplace(key(w), value).second)
          << "two words at memory " << w.memory << " bank " << w.bank << " row " << w.row
          << " column " << w.column;
    });
    EXPECT_LT(max_row, layout.rows_used());
    for (int64_t z = 0; z < dims[2]; ++z) {
      for (int64_t y = 0; y < dims[1]; ++y) {
        for (int64_t x = 0; x < dims[0]; ++x) {
          const Vec3i base{x, y, z};
          const VoxelLayout::Neighbourhood n = layout.neighbourhood(base);
          if (c.organisation != MemoryOrganisation::Linear) {
            std::set<unsigned> memories;
            for (const WordLocation& w : n.words) memories.insert(w.memory);
            ASSERT_EQ(memories.size(), n.words.size()) << "a memory read twice";
          }
          const auto want = volume.read_neighbours(dmvr::neighbour_box(base, dims));
          for (int d = 0; d < 8; ++d) {
            const auto it = image.find(key(n.words.at(n.word_of[d])));
            ASSERT_NE(it, image.end()) << "neighbour " << d << " reads a word never written";
            const uint32_t got = static_cast<uint32_t>(it->second >> (32 * n.half_of[d]));
            ASSERT_EQ(got, want[d]) << "neighbour " << d << " of " << x << "," << y << "," << z;
          }
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    VoxelLayout, VoxelLayoutTest,
    testing::Values(LayoutCase{MemoryOrganisation::Cubic8, BankMap::Linear, 512},
                    LayoutCase{MemoryOrganisation::Cubic8, BankMap::Xy, 8},
                    LayoutCase{MemoryOrganisation::Cubic8, BankMap::Linear, 64},
                    LayoutCase{MemoryOrganisation::Dimm4, BankMap::Linear, 8},
                    LayoutCase{MemoryOrganisation::Dimm4, BankMap::Xy, 64},
                    LayoutCase{MemoryOrganisation::Cubic64, BankMap::Linear, 8},
                    LayoutCase{MemoryOrganisation::Cubic64, BankMap::Xy, 512},
                    LayoutCase{MemoryOrganisation::Linear, BankMap::Linear, 8},
                    LayoutCase{MemoryOrganisation::Linear, BankMap::Linear, 512}),
    [](const testing::TestParamInfo<LayoutCase>& info) {
      return dmvr::to_string(info.param.organisation) + "_" +
             dmvr::to_string(info.param.bank_map) + "_" + std::to_string(info.param.columns);
    });

TEST(VoxelLayout, BlocksFillRows) {
  // cubic8 at 512 columns: the 8x8x8 local words of one block share a bank and a row, and the
  // block beside it in x is in another bank (linear map) or in another bank and row (xy map).
  VoxelLayoutConfig config;
  const VoxelLayout layout(config, {64, 64, 64});
  const WordLocation a = layout.locate({0, 0, 0}), b = layout.locate({14, 14, 14});
  EXPECT_EQ(a.bank, b.bank);
  EXPECT_EQ(a.row, b.row);
  EXPECT_NE(a.column, b.column);
  EXPECT_NE(layout.locate({16, 0, 0}).bank, a.bank);
  config.bank_map = BankMap::Xy;
  const VoxelLayout xy(config, {64, 64, 64});
  EXPECT_NE(xy.locate({16, 0, 0}).bank, xy.locate({0, 0, 0}).bank);
  EXPECT_NE(xy.locate({0, 16, 0}).bank, xy.locate({0, 0, 0}).bank);
  EXPECT_NE(xy.locate({16, 16, 0}).bank, xy.locate({16, 0, 0}).bank);
}

TEST(VoxelLayout, CapacityOfTheDefaultPart) {
  // 4 banks x 4096 rows x 512 words per memory. 256^3 fits every organisation; a volume that
  // does not is an error naming it.
  VoxelLayoutConfig config;
  for (const auto organisation : {MemoryOrganisation::Cubic8, MemoryOrganisation::Dimm4,
                                  MemoryOrganisation::Cubic64, MemoryOrganisation::Linear}) {
    config.organisation = organisation;
    const VoxelLayout layout(config, {256, 256, 256});
    EXPECT_LE(layout.rows_used(), 4096u) << dmvr::to_string(organisation);
  }
  config.organisation = MemoryOrganisation::Cubic8;
  EXPECT_EQ(VoxelLayout(config, {256, 256, 256}).rows_used(), (17u * 17 * 17 + 3) / 4);
  try {
    VoxelLayout(config, {512, 512, 512});
    FAIL() << "512^3 fitted";
  } catch (const dmvr::Error& e) {
    EXPECT_STREQ(e.what(), "voxel layout: volume 512x512x512 in cubic8 needs 8985 rows per "
                           "bank, the memory has 4096");
  }
  config.columns = 100;
  EXPECT_THROW(VoxelLayout(config, {8, 8, 8}), dmvr::Error);
}

}  // namespace
