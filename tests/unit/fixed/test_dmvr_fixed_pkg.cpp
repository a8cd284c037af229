// dmvr_fixed_pkg against its C++ mirror, in every configuration of hdl/configs: the widths the
// package was built with equal dmvr::load_formats() of the configuration (the start-up check
// of every verilated configuration), and each operation equals its fixed_ops.h twin on random
// and extreme operands within the stated ranges.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "dmvr/fixed_ops.h"
#include "dmvr/formats_io.h"
#include "dmvr/harness/formats_check.h"
#include "dmvr/harness/random.h"
#include "dmvr/harness/seed.h"
#include "fixed_configs.h"

namespace {

using dmvr::sim::Rng;

struct Vector {
  int64_t a, b;
  unsigned sh, bits;
};

// The operations' outputs for one operand vector, from either side.
struct Results {
  int64_t asr_rnd, asr_trn, sat_u, sat_s, mul_rnd, mul_rnd_sat_u;
  bool operator==(const Results&) const = default;
};

Results model(const Vector& v) {
  return {dmvr::asr_rnd(v.a, v.sh),         dmvr::asr_trn(v.a, v.sh),
          dmvr::sat_u(v.a, v.bits),         dmvr::sat_s(v.a, v.bits),
          dmvr::mul_rnd(v.a, v.b, v.sh),    dmvr::mul_rnd_sat_u(v.a, v.b, v.sh, v.bits)};
}

// One configuration's verilated wrapper behind a common face.
class Config {
 public:
  virtual ~Config() = default;
  virtual dmvr::Formats built() const = 0;
  virtual Results eval(const Vector& v) = 0;
};

template <class Model, class Pkg>
class VerilatedConfig final : public Config {
 public:
  dmvr::Formats built() const override { return dmvr::sim::package_formats<Pkg>(); }
  Results eval(const Vector& v) override {
    m_->a_i = static_cast<uint64_t>(v.a);
    m_->b_i = static_cast<uint64_t>(v.b);
    m_->sh_i = v.sh;
    m_->bits_i = v.bits;
    m_->eval();
    auto s = [](uint64_t x) { return static_cast<int64_t>(x); };
    return {s(m_->asr_rnd_o), s(m_->asr_trn_o), s(m_->sat_u_o),
            s(m_->sat_s_o),   s(m_->mul_rnd_o), s(m_->mul_rnd_sat_u_o)};
  }

 private:
  std::unique_ptr<VerilatedContext> ctx_ = std::make_unique<VerilatedContext>();
  std::unique_ptr<Model> m_ = std::make_unique<Model>(ctx_.get());
};

struct ConfigCase {
  const char* name;
  std::unique_ptr<Config> (*make)();
};

#define DMVR_CONFIG_CASE(name)                                                           \
  {#name, [] {                                                                           \
     return std::unique_ptr<Config>(                                                     \
         new VerilatedConfig<Vdmvr_fixed_ops_##name, Vdmvr_fixed_ops_##name##_dmvr_fixed_pkg>); \
   }},
const ConfigCase kConfigs[] = {DMVR_CONFIG_MODELS(DMVR_CONFIG_CASE)};
#undef DMVR_CONFIG_CASE

class FixedPkg : public ::testing::TestWithParam<ConfigCase> {};

TEST_P(FixedPkg, BuiltWidthsEqualTheConfiguration) {
  const std::unique_ptr<Config> config = GetParam().make();
  const dmvr::Formats expected = dmvr::load_formats(dmvr::config_file(GetParam().name));
  EXPECT_NO_THROW(dmvr::sim::require_formats(GetParam().name, config->built(), expected));
  if (std::string(GetParam().name) == "default") {
    EXPECT_EQ(config->built(), dmvr::kDefaultFormats) << "hdl/pkg and formats.h disagree";
  } else {
    EXPECT_NE(config->built(), dmvr::kDefaultFormats) << "a configuration equal to the default";
  }
}

// Operands with random bit lengths (so small and large values are both common), the extremes
// of each range, and the rounding ties that tell half-up from other rules.
std::vector<Vector> vectors(uint64_t seed) {
  Rng rng(seed);
  auto signed_value = [&](unsigned max_bits) {
    const unsigned len = static_cast<unsigned>(rng.below(max_bits + 1));
    const int64_t mag = len == 0 ? 0 : static_cast<int64_t>(rng.next() >> (64 - len));
    return rng.below(2) ? -mag : mag;
  };
  std::vector<Vector> out;
  const int64_t limit = (int64_t{1} << 62) - 1;
  for (unsigned sh : {0u, 1u, 2u, 20u, 61u, 62u})
    for (int64_t a : {int64_t{0}, int64_t{1}, int64_t{-1}, limit, -limit, int64_t{3} << 19,
                      -(int64_t{3} << 19), int64_t{1} << 19, -(int64_t{1} << 19)})
      for (unsigned bits : {1u, 8u, 62u}) out.push_back({a, sh ? 1 : 0, sh, bits});
  for (int i = 0; i < 20000; ++i) {
    const unsigned la = static_cast<unsigned>(rng.below(62));
    Vector v{signed_value(la), signed_value(61 - la), static_cast<unsigned>(rng.below(63)),
             static_cast<unsigned>(1 + rng.below(62))};
    out.push_back(v);
  }
  return out;
}

TEST_P(FixedPkg, OperationsEqualTheirTwins) {
  const std::unique_ptr<Config> config = GetParam().make();
  const uint64_t seed = dmvr::sim::test_seed("dmvr_fixed_pkg");
  int checked = 0;
  for (const Vector& v : vectors(seed)) {
    const Results rtl = config->eval(v), cpp = model(v);
    ASSERT_EQ(rtl.asr_rnd, cpp.asr_rnd) << "asr_rnd(" << v.a << ", " << v.sh << ")";
    ASSERT_EQ(rtl.asr_trn, cpp.asr_trn) << "asr_trn(" << v.a << ", " << v.sh << ")";
    ASSERT_EQ(rtl.sat_u, cpp.sat_u) << "sat_u(" << v.a << ", " << v.bits << ")";
    ASSERT_EQ(rtl.sat_s, cpp.sat_s) << "sat_s(" << v.a << ", " << v.bits << ")";
    ASSERT_EQ(rtl.mul_rnd, cpp.mul_rnd) << "mul_rnd(" << v.a << ", " << v.b << ", " << v.sh << ")";
    ASSERT_EQ(rtl.mul_rnd_sat_u, cpp.mul_rnd_sat_u)
        << "mul_rnd_sat_u(" << v.a << ", " << v.b << ", " << v.sh << ", " << v.bits << ")";
    ++checked;
  }
  EXPECT_GT(checked, 20000);
}

INSTANTIATE_TEST_SUITE_P(Configs, FixedPkg, ::testing::ValuesIn(kConfigs),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
