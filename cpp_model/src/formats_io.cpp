#include "dmvr/formats_io.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "dmvr/error.h"

namespace dmvr {

void validate_formats(const Formats& f, const std::string& where) {
  auto require = [&](bool ok, const std::string& rule) {
    if (!ok) throw Error(where + ": " + rule);
  };
#define DMVR_FORMAT_RANGE(key, constant, lo, hi)                                     \
  require(f.key >= (lo) && f.key <= (hi), #key " = " + std::to_string(f.key) +       \
                                              " is out of range [" #lo ", " #hi "]");
  DMVR_FORMAT_FIELDS(DMVR_FORMAT_RANGE)
#undef DMVR_FORMAT_RANGE
  // Ray origins lie up to a bounding radius (< 2^dim_bits) outside the box, on either side.
  require(f.pos_int >= f.dim_bits + 2, "pos_int must be at least dim_bits + 2");
  // Position products (coordinate times count) stay within 64-bit intermediates.
  require(f.pos_int + f.pos_frac <= 40, "pos_int + pos_frac must be at most 40");
  require(f.density_bits + 3 * f.gradient_bits <= 32,
          "density_bits + 3 * gradient_bits must fit the 32-bit voxel word");
  require(f.accum_bits >= std::max(f.color_bits, f.alpha_bits),
          "accum_bits must be at least color_bits and alpha_bits");
  require(f.weight_bits <= f.pos_frac, "weight_bits must be at most pos_frac");
  require(f.normal_frac <= f.rsqrt_frac, "normal_frac must be at most rsqrt_frac");
  require(f.spec_index_bits <= f.normal_frac, "spec_index_bits must be at most normal_frac");
  require(f.rsqrt_frac + f.pos_frac <= 56, "rsqrt_frac + pos_frac must be at most 56");
  require(f.dir_frac + f.rsqrt_frac <= 56, "dir_frac + rsqrt_frac must be at most 56");
  require(f.color_bits <= 2 * f.normal_frac, "color_bits must be at most 2 * normal_frac");
  require(f.tf_frac_bits <= f.weight_bits, "tf_frac_bits must be at most weight_bits");
  // The reflectance map's bilinear sum: entries u(NF+2).NF times two weights of NF bits.
  require(3 * f.normal_frac <= 57, "3 * normal_frac must be at most 57");
}

Formats load_formats(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) throw Error(where + ": cannot open the configuration");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(where + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) throw Error(where + ": expected an object");
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "description" && it.key() != "formats")
      throw Error(where + ": " + it.key() + ": unknown key");
  if (!doc.contains("formats") || !doc["formats"].is_object())
    throw Error(where + ": needs a \"formats\" object");
  const nlohmann::json& fields = doc["formats"];
  Formats f;
  std::set<std::string> known;
  auto read = [&](const char* key, int& out) {
    known.insert(key);
    const std::string at = where + ": formats." + key;
    if (!fields.contains(key)) throw Error(at + ": missing");
    if (!fields[key].is_number_integer()) throw Error(at + ": expected an integer");
    const long long v = fields[key].get<long long>();
    if (v < 0 || v > 64) throw Error(at + ": " + std::to_string(v) + " is out of range");
    out = static_cast<int>(v);
  };
#define DMVR_FORMAT_READ(key, constant, lo, hi) read(#key, f.key);
  DMVR_FORMAT_FIELDS(DMVR_FORMAT_READ)
#undef DMVR_FORMAT_READ
  for (auto it = fields.begin(); it != fields.end(); ++it)
    if (!known.count(it.key())) throw Error(where + ": formats." + it.key() + ": unknown key");
  validate_formats(f, where);
  return f;
}

std::vector<std::string> config_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(DMVR_CONFIG_DIR))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path config_file(const std::string& name) {
  // A file name (NAME.json, with its directory) is taken as it is; it must exist.
  if (name.ends_with(".json")) {
    if (std::filesystem::is_regular_file(name)) return name;
    throw Error("configuration file " + name + " does not exist");
  }
  const std::filesystem::path dir = DMVR_CONFIG_DIR;
  const std::filesystem::path file = dir / (name + ".json");
  if (std::filesystem::exists(file)) return file;
  std::string list;
  for (const auto& n : config_names()) list += (list.empty() ? "" : ", ") + n;
  throw Error("configuration '" + name + "' not found in " + dir.string() + " (there: " + list +
              ")");
}

}  // namespace dmvr
