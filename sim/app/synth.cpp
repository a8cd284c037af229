#include "synth.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dmvr/error.h"
#include "dmvr/formats_io.h"

namespace dmvr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Resources of one module with everything below it.
struct Resources {
  long luts = 0, lut_ram = 0, ffs = 0, bram = 0, dsp = 0;
  void add(const Resources& r, long times) {
    luts += times * r.luts;
    lut_ram += times * r.lut_ram;
    ffs += times * r.ffs;
    bram += times * r.bram;
    dsp += times * r.dsp;
  }
};

bool starts(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// LUTs a distributed-RAM or shift-register primitive occupies (0: not one): a LUT4 per 16x1 port
// on Virtex-E, a LUT6 per 64x1 (or 32x2) port on 7-series.
long lut_ram_luts(const std::string& type) {
  static const std::pair<const char*, long> kLuts[] = {
      {"RAM16X1S", 1}, {"RAM16X1D", 2}, {"RAM32X1S", 2}, {"RAM32X1D", 2}, {"RAM32M", 4},
      {"RAM64M", 4},   {"RAM64X1S", 1}, {"RAM64X1D", 2}, {"RAM128X1S", 2}, {"RAM128X1D", 4},
      {"RAM256X1S", 4}, {"SRL16", 1},   {"SRLC16", 1},   {"SRLC32", 1}};
  for (const auto& [name, luts] : kLuts)
    if (starts(type, name)) return luts;
  return 0;
}

// A Xilinx primitive's contribution (carry chains, muxes and inverters are not counted).
void count_primitive(const std::string& type, long n, Resources& r) {
  if (starts(type, "LUT")) r.luts += n;
  else if (const long luts = lut_ram_luts(type); luts > 0) r.lut_ram += luts * n;
  else if (starts(type, "FD")) r.ffs += n;
  else if (starts(type, "RAMB36")) r.bram += 2 * n;  // counted in 18 Kbit halves on xc7
  else if (starts(type, "RAMB")) r.bram += n;        // RAMB18E1, or Virtex's 4 Kbit RAMB4
  else if (starts(type, "DSP48") || starts(type, "MULT")) r.dsp += n;
}

// "$paramod\dmvr_skid_buffer\Width=51" -> "dmvr_skid_buffer"; "\dmvr_rpu" -> "dmvr_rpu".
std::string module_name(const std::string& id) {
  std::string s = id;
  if (starts(s, "$paramod")) {
    s = s.substr(s.find('\\') + 1);
    s = s.substr(0, s.find('\\'));
  }
  if (!s.empty() && s[0] == '\\') s = s.substr(1);
  return s;
}

// Quoted for the shell.
std::string quote(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

int run_synth(const SynthArgs& args) {
  if (args.unit != "rpu") throw Error("synth: unknown unit '" + args.unit + "' (there: rpu)");
  if (args.family != "xc7" && args.family != "xcv")
    throw Error("synth: --family must be xc7 or xcv, not '" + args.family + "'");
  (void)config_file(args.config);  // an unknown configuration is an error here
  const fs::path package = args.config == "default"
                               ? fs::path(DMVR_SOURCE_DIR) / "hdl/pkg/dmvr_fixed_pkg.sv"
                               : fs::path(DMVR_BUILD_DIR) / "hdl_configs" / args.config /
                                     "dmvr_fixed_pkg.sv";
  if (!fs::exists(package))
    throw Error("synth: " + package.string() + " is missing (configure the build again)");
  if (std::system("yosys -V > /dev/null 2>&1") != 0)
    throw Error("synth: yosys is not on the PATH (scripts/install-deps installs it)");

  const fs::path dir = fs::temp_directory_path() / ("dmvr_synth_" + std::to_string(getpid()));
  fs::create_directories(dir);
  // Paths in the script go unquoted (Yosys keeps quotes in some commands' file names).
  std::string sources = package.string();
  std::stringstream hdl(DMVR_RPU_HDL);
  for (std::string f; std::getline(hdl, f, ',');)
    sources += " " + (fs::path(DMVR_SOURCE_DIR) / f).string();
  const fs::path stat = dir / "stat.json";
  {
    std::ofstream ys(dir / "synth.ys");
    ys << "read_verilog -sv " << sources << "\n";
    // chparam derives a $paramod top (`hierarchy -chparam` hits an assertion of Yosys 0.23
    // here); the rename gives it its name back for the report.
    if (args.ray_slots) ys << "chparam -set RaySlots " << args.ray_slots << " dmvr_rpu\n";
    ys << "hierarchy -check -top dmvr_rpu\n"
       << (args.ray_slots ? "rename -top dmvr_rpu\n" : "")
       << "synth_xilinx -family " << args.family << " -top dmvr_rpu -noiopad -noclkbuf\n"
       << "check -assert\n"
       << "tee -q -o " << stat.string() << " stat -json\n";
  }
  std::fprintf(stderr, "synth: yosys synth_xilinx -family %s of dmvr_rpu (%s), hierarchy kept...\n",
               args.family.c_str(), args.config.c_str());
  const std::string cmd = "yosys -q -l " + quote((dir / "yosys.log").string()) + " -s " +
                          quote((dir / "synth.ys").string()) + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(stat)) {
    const std::string log = (dir / "yosys.log").string();
    throw Error("synth: yosys failed; its log is " + log);
  }
  // Yosys 0.23 writes `stat -json` of a hierarchy malformed after the "modules" object (the
  // text summary spills into it), so only that object is parsed: up to its matching brace.
  std::stringstream text;
  text << std::ifstream(stat).rdbuf();
  const std::string raw = text.str();
  const std::size_t key = raw.find("\"modules\"");
  std::size_t end = raw.find('{', key);
  for (int depth = 0; end < raw.size(); ++end) {
    depth += raw[end] == '{' ? 1 : raw[end] == '}' ? -1 : 0;
    if (depth == 0) break;
  }
  if (key == std::string::npos || end >= raw.size())
    throw Error("synth: no module statistics in " + stat.string());
  const json report = json::parse("{" + raw.substr(key, end - key + 1) + "}");
  fs::remove_all(dir);

  // Each module's own primitives and its submodules, then totals by recursion.
  const json& modules = report.at("modules");
  std::map<std::string, Resources> total;
  const std::function<Resources(const std::string&)> resources = [&](const std::string& id) {
    if (auto it = total.find(id); it != total.end()) return it->second;
    Resources r;
    for (const auto& [type, n] : modules.at(id).at("num_cells_by_type").items()) {
      if (modules.contains(type)) r.add(resources(type), n.get<long>());
      else count_primitive(type, n.get<long>(), r);
    }
    return total[id] = r;
  };
  const std::string top = "\\dmvr_rpu";
  Resources own;
  std::vector<std::pair<std::string, Resources>> units;
  for (const auto& [type, n] : modules.at(top).at("num_cells_by_type").items()) {
    if (modules.contains(type)) {
      Resources r;
      r.add(resources(type), n.get<long>());
      units.emplace_back(module_name(type), r);
    } else {
      count_primitive(type, n.get<long>(), own);
    }
  }
  units.emplace_back("dmvr_rpu (registers, counters)", own);
  const Resources all = resources(top);

  const bool xcv = args.family == "xcv";
  const char* bram_name = xcv ? "RAMB4" : "RAMB18";
  std::printf("dmvr_rpu, configuration %s, RaySlots %s, Yosys 0.23 synth_xilinx -family %s\n",
              args.config.c_str(),
              args.ray_slots ? std::to_string(args.ray_slots).c_str() : "default",
              args.family.c_str());
  std::printf("%-32s %9s %9s %9s %8s %6s\n", "unit", xcv ? "LUT4" : "LUT", "LUT RAM", "FF",
              bram_name, xcv ? "MULT" : "DSP48");
  json rows = json::array();
  const auto row = [&](const std::string& name, const Resources& r) {
    std::printf("%-32s %9ld %9ld %9ld %8ld %6ld\n", name.c_str(), r.luts, r.lut_ram, r.ffs,
                r.bram, r.dsp);
    rows.push_back({{"unit", name}, {"luts", r.luts}, {"lut_ram", r.lut_ram}, {"ffs", r.ffs},
                    {"bram", r.bram}, {"multipliers", r.dsp}});
  };
  for (const auto& [name, r] : units) row(name, r);
  row("total", all);
  json out = {{"family", args.family}, {"config", args.config}, {"units", rows}};
  if (args.ray_slots) out["ray_slots"] = args.ray_slots;
  if (xcv) {
    // XCV2000E: 38,400 LUT4 and 160 RAMB4 (4 Kbit) block RAMs; LUTs as RAM count too.
    const bool fits = all.luts + all.lut_ram <= 38400 && all.bram <= 160;
    std::printf("XCV2000E (38,400 LUT4, 160 block RAMs): %ld LUT4 with LUT RAM (%.0f %%), %ld "
                "block RAMs: %s\n",
                all.luts + all.lut_ram, 100.0 * double(all.luts + all.lut_ram) / 38400.0,
                all.bram, fits ? "fits" : "does not fit");
    out["xcv2000e_fits"] = fits;
  }
  if (!args.json_out.empty()) {
    std::ofstream(args.json_out) << out.dump(2) << "\n";
    if (!fs::exists(args.json_out)) throw Error(args.json_out + ": cannot write");
  }
  return 0;
}

}  // namespace dmvr
