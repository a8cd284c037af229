// Fixed-point configurations and the rounding operations' definitions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dmvr/error.h"
#include "dmvr/fixed_ops.h"
#include "dmvr/formats_io.h"

namespace {

namespace fs = std::filesystem;

TEST(Formats, EveryConfigurationLoadsAndDefaultIsTheMirror) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(dmvr::config_file("default").parent_path())) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(dmvr::load_formats(e.path()));
    ++count;
  }
  EXPECT_GE(count, 4) << "a default and at least three other configurations";
  EXPECT_EQ(dmvr::load_formats(dmvr::config_file("default")), dmvr::kDefaultFormats);
  EXPECT_NO_THROW(dmvr::validate_formats(dmvr::kDefaultFormats, "default"));
}

TEST(Formats, UnknownConfigurationListsTheKnownOnes) {
  try {
    dmvr::config_file("huge");
    FAIL();
  } catch (const dmvr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'huge'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("default"), std::string::npos);
  }
}

std::string error_of(const std::string& text) {
  const fs::path file = fs::temp_directory_path() / "dmvr_bad_config.json";
  std::ofstream(file) << text;
  try {
    dmvr::load_formats(file);
  } catch (const dmvr::Error& e) {
    fs::remove(file);
    return e.what();
  }
  fs::remove(file);
  return "";
}

std::string with_default(const std::string& key, const std::string& value) {
  std::string fields;
#define DMVR_FIELD(k, constant, lo, hi)                                          \
  if (#k != key) fields += std::string(fields.empty() ? "" : ", ") + "\"" #k "\": " + \
                           std::to_string(dmvr::kDefaultFormats.k);
  DMVR_FORMAT_FIELDS(DMVR_FIELD)
#undef DMVR_FIELD
  if (!value.empty()) fields += ", \"" + key + "\": " + value;
  return "{\"formats\": {" + fields + "}}";
}

TEST(Formats, BadConfigurationsNameTheKeyAndTheRule) {
  EXPECT_NE(error_of(with_default("pos_frac", "")).find("formats.pos_frac: missing"),
            std::string::npos);
  EXPECT_NE(error_of(with_default("pos_frac", "2.5")).find("integer"), std::string::npos);
  EXPECT_NE(error_of(with_default("pos_frac", "31")).find("pos_frac = 31 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(with_default("guard_bits", "3")).find("formats.guard_bits: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(with_default("pos_int", "11")).find("dim_bits + 2"), std::string::npos);
  EXPECT_NE(error_of(with_default("gradient_bits", "9")).find("32-bit voxel word"),
            std::string::npos);
  EXPECT_NE(error_of(with_default("accum_bits", "10")).find("accum_bits"), std::string::npos);
  EXPECT_NE(error_of("{\"formats\": {}, \"extra\": 1}").find("extra: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("[").find("not valid JSON"), std::string::npos);
  EXPECT_TRUE(error_of(with_default("pos_frac", "20")).empty());
}

TEST(FixedOps, RoundingIsHalfUpAndTruncationIsFloor) {
  EXPECT_EQ(dmvr::asr_rnd(3, 1), 2);    // 1.5 -> 2
  EXPECT_EQ(dmvr::asr_rnd(-3, 1), -1);  // -1.5 -> -1 (half up, not away from zero)
  EXPECT_EQ(dmvr::asr_rnd(5, 2), 1);    // 1.25 -> 1
  EXPECT_EQ(dmvr::asr_rnd(-5, 2), -1);  // -1.25 -> -1
  EXPECT_EQ(dmvr::asr_rnd(7, 0), 7);
  EXPECT_EQ(dmvr::asr_trn(-1, 4), -1);  // floor
  EXPECT_EQ(dmvr::asr_trn(15, 4), 0);
  EXPECT_EQ(dmvr::sat_u(-5, 8), 0);
  EXPECT_EQ(dmvr::sat_u(300, 8), 255);
  EXPECT_EQ(dmvr::sat_s(200, 8), 127);
  EXPECT_EQ(dmvr::sat_s(-200, 8), -128);
  EXPECT_EQ(dmvr::mul_rnd(255, 128, 8), 128);  // 127.5 -> 128
  EXPECT_EQ(dmvr::mul_rnd_sat_u(255, 512, 8, 8), 255);
}

}  // namespace
