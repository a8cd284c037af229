// The fixed model's datapath uses no division, remainder, sqrt or floating point (DESIGN §2.1).
// -mgeneral-regs-only rejects floating point when src/fixed is compiled; this test rejects `/`,
// `%` and sqrt in the datapath sources and the headers they share (comments, string literals
// and #include lines removed first).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace {

namespace fs = std::filesystem;

std::string code_only(const std::string& text) {
  static const std::regex comments(R"(//[^\n]*|/\*[\s\S]*?\*/)");
  static const std::regex strings(R"("(\\.|[^"\\])*"|'(\\.|[^'\\])*')");
  static const std::regex includes(R"(#include[^\n]*)");
  std::string s = std::regex_replace(text, comments, " ");
  s = std::regex_replace(s, strings, "\"\"");
  return std::regex_replace(s, includes, " ");
}

TEST(DatapathRules, NoDivisionRemainderSqrtOrFloatingPoint) {
  const fs::path root = fs::path(DMVR_ASSETS).parent_path() / "cpp_model";
  std::vector<fs::path> files = {root / "include/dmvr/fixed_ops.h",
                                 root / "include/dmvr/formats.h",
                                 root / "include/dmvr/scan_control.h"};
  for (const char* dir : {"src/fixed", "include/dmvr/fixed"})
    for (const auto& e : fs::directory_iterator(root / dir))
      if (e.path().filename() != "host_setup.h") files.push_back(e.path());  // host side
  ASSERT_GE(files.size(), 10u);
  static const std::regex forbidden(R"([/%]|\bsqrt\b|\bfloat\b|\bdouble\b)");
  for (const fs::path& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    const std::string code = code_only(text.str());
    std::smatch m;
    EXPECT_FALSE(std::regex_search(code, m, forbidden))
        << f << ": '" << m.str() << "' near: " << code.substr(m.position() > 40 ? m.position() - 40 : 0, 80);
  }
}

}  // namespace
