#include "sweep.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dmvr/error.h"
#include "dmvr/formats_io.h"
#include "dmvr/metrics.h"
#include "dmvr/scene.h"
#include "dmvr/scene_volume.h"
#include "models.h"
#include "svg_chart.h"

namespace dmvr {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// The swept keys and their values.

struct Axis {
  std::string key;
  std::vector<std::string> values;  // canonical text: strings as given, other JSON re-dumped
};

// A value is a JSON literal where it parses as one (0.5, true, [1,0,0]), a string otherwise.
json value_json(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    return json(text);
  }
}

std::string canonical(const std::string& text) {
  const json v = value_json(text);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// "KEY=V1,V2,...": values split at commas outside brackets and quotes, so [1,0,0] is one value.
Axis parse_set(const std::string& set) {
  const auto eq = set.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set '" + set + "': expected KEY=V1,V2,...");
  Axis axis{set.substr(0, eq), {}};
  if (axis.key != "config") {
    std::size_t start = 0;
    while (true) {
      const auto dot = axis.key.find('.', start);
      const std::string part = axis.key.substr(start, dot - start);
      if (part.empty() || part.find_first_of(" \t\"[]{}") != std::string::npos)
        throw Error("--set '" + set + "': '" + axis.key + "' is not a dotted key path");
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }
  const std::string list = set.substr(eq + 1);
  int depth = 0;
  bool quoted = false;
  std::string value;
  for (std::size_t i = 0; i <= list.size(); ++i) {
    const char c = i < list.size() ? list[i] : ',';
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted) {
      if (value.empty()) throw Error("--set '" + set + "': empty value in the list");
      axis.values.push_back(canonical(value));
      value.clear();
    } else {
      value += c;
    }
  }
  std::set<std::string> seen;
  for (const std::string& v : axis.values)
    if (!seen.insert(v).second) throw Error("--set '" + set + "': value " + v + " given twice");
  return axis;
}

// Sets doc.KEY = value, creating the objects on the way.
void set_path(json& doc, const std::string& key, const json& value, const std::string& scene) {
  json* node = &doc;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot - start);
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    node = &(*node)[part];
    if (node->is_null()) *node = json::object();
    if (!node->is_object())
      throw Error(scene + ": " + key.substr(0, dot) + ": is not an object, cannot set " + key);
    start = dot + 1;
  }
}

// ---------------------------------------------------------------------------------------------
// Points: one scene and configuration each, all validated before anything is rendered.

struct Point {
  std::vector<std::string> values;  // one per axis
  Scene scene;
  std::string config = "default";
  std::string volume_key;  // points with equal keys render the same Volume
};

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) s += separator;
    s += parts[i];
  }
  return s;
}

std::string describe(const std::vector<Axis>& axes, const std::vector<std::string>& values) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < axes.size(); ++i) parts.push_back(axes[i].key + "=" + values[i]);
  return join(parts, " ");
}

json read_scene_json(const std::string& file) {
  load_scene(file);  // the scene itself must be valid, with the scene parser's messages
  std::ifstream in(file);
  return json::parse(in);
}

std::vector<Point> make_points(const std::vector<Axis>& axes, const std::string& scene_file) {
  const json base = read_scene_json(scene_file);
  for (const Axis& a : axes)
    if (a.key == "config")
      for (const std::string& name : a.values) {
        try {
          load_formats(config_file(name));
        } catch (const Error& e) {
          throw Error(std::string("--set config=") + name + ": " + e.what());
        }
      }
  std::vector<Point> points;
  std::vector<std::size_t> index(axes.size(), 0);
  while (true) {
    Point p;
    json doc = base;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const std::string& v = axes[i].values[index[i]];
      p.values.push_back(v);
      if (axes[i].key == "config")
        p.config = v;
      else
        set_path(doc, axes[i].key, value_json(v), scene_file);
    }
    p.scene = parse_scene(doc, scene_file);
    json volume = doc["volume"];
    volume.erase("gradient");  // applied by the models, not part of the loaded volume
    p.volume_key = volume.dump();
    points.push_back(std::move(p));
    // Odometer, the last key fastest.
    std::size_t k = axes.size();
    while (k > 0 && ++index[k - 1] == axes[k - 1].values.size()) index[--k] = 0;
    if (k == 0) break;
  }
  return points;
}

// ---------------------------------------------------------------------------------------------
// Rows and the CSV file.

const char* const kPairs[][2] = {{"fixed", "float"}, {"float", "exact"}, {"fixed", "exact"}};
const char* const kModels[] = {"fixed", "float", "exact"};

std::vector<std::string> figure_columns() {
  std::vector<std::string> c;
  for (const auto& p : kPairs)
    for (const char* m : {"psnr_db", "ssim", "max_error"})
      c.push_back(std::string(p[0]) + "_" + p[1] + "_" + m);
  for (const char* model : kModels)
    for (const char* s : {"samples", "rays", "terminated_rays", "wall_seconds"})
      c.push_back(std::string(model) + "_" + s);
  return c;
}

using Row = std::vector<std::string>;

struct Table {
  std::vector<std::string> columns;
  std::size_t n_keys = 0;  // scene and the axes, the identity of a row
  std::vector<Row> rows;

  std::size_t col(const std::string& name) const {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                    columns.begin());
  }
  static std::string id(const Row& r, std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) s += r[i] + '\x1f';
    return s;
  }
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_line(const Row& r) {
  std::vector<std::string> fields;
  for (const std::string& f : r) fields.push_back(csv_field(f));
  return join(fields, ",") + "\n";
}

Row parse_csv_line(const std::string& line) {
  Row r(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      r.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      r.emplace_back();
    } else {
      r.back() += c;
    }
  }
  return r;
}

// Rows of an existing CSV; its header must be `columns` exactly.
std::vector<Row> read_csv(const fs::path& file, const std::vector<std::string>& columns) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot read");
  std::string line;
  if (!std::getline(in, line)) return {};
  if (parse_csv_line(line) != columns)
    throw Error(file.string() + ": has the columns " + line + "; this sweep writes " +
                join(columns, ",") + " (use another file, or remove it)");
  std::vector<Row> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    Row r = parse_csv_line(line);
    if (r.size() != columns.size())
      throw Error(file.string() + ":" + std::to_string(n) + ": " + std::to_string(r.size()) +
                  " fields, the header has " + std::to_string(columns.size()));
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Infinite PSNR (identical images) is "inf", which std::stod and most CSV readers accept.
std::string psnr_text(double db, const char* format) {
  return std::isinf(db) ? "inf" : fmt(format, db);
}

// ---------------------------------------------------------------------------------------------
// Outputs.

void check_writable_location(const std::string& file, const std::string& what) {
  if (file.empty()) return;
  const fs::path p(file);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir))
    throw Error(file + ": cannot write the " + what + ": directory " + dir.string() +
                " does not exist");
}

void write_file(const std::string& file, const std::string& text) {
  const std::string partial = file + ".partial";
  {
    std::ofstream out(partial);
    out << text;
    if (!out) throw Error(file + ": cannot write");
  }
  fs::rename(partial, file);
}

// The key columns whose value differs between rows.
std::vector<std::size_t> varying_key_columns(const Table& t) {
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < t.n_keys; ++c)
    for (const Row& r : t.rows)
      if (r[c] != t.rows.front()[c]) {
        cols.push_back(c);
        break;
      }
  return cols;
}

// Keys with one value in every row are named above the table, not repeated in each row
// (with fewer than two rows every key is a column).
std::string markdown_table(const Table& t) {
  const auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  };
  std::vector<std::size_t> key_cols = varying_key_columns(t);
  std::vector<std::string> head, same;
  if (t.rows.size() < 2) {
    key_cols.clear();
    for (std::size_t c = 0; c < t.n_keys; ++c) key_cols.push_back(c);
  } else {
    for (std::size_t c = 0; c < t.n_keys; ++c)
      if (std::find(key_cols.begin(), key_cols.end(), c) == key_cols.end())
        same.push_back(t.columns[c] + "=" + t.rows.front()[c]);
  }
  for (std::size_t c : key_cols) head.push_back(t.columns[c]);
  for (const auto& p : kPairs) {
    const std::string pair = std::string(p[0]) + "–" + p[1];
    head.insert(head.end(), {pair + " PSNR dB", pair + " SSIM", pair + " max"});
  }
  head.insert(head.end(), {"rays", "samples fixed / float / exact",
                           "terminated fixed / float / exact", "wall s fixed / float / exact"});
  std::ostringstream o;
  if (!same.empty()) o << "In every row: " << cell(join(same, ", ")) << ".\n\n";
  o << "|";
  for (const auto& h : head) o << " " << cell(h) << " |";
  o << "\n|";
  for (std::size_t i = 0; i < head.size(); ++i) o << (i < key_cols.size() ? "---|" : "---:|");
  o << "\n";
  for (const Row& r : t.rows) {
    const auto v = [&](const std::string& c) { return r[t.col(c)]; };
    const auto per_model = [&](const std::string& what, const char* format) {
      std::vector<std::string> parts;
      for (const char* m : kModels) {
        const std::string x = v(std::string(m) + "_" + what);
        parts.push_back(format ? fmt(format, std::stod(x)) : x);
      }
      return join(parts, " / ");
    };
    o << "|";
    for (std::size_t c : key_cols) o << " " << cell(r[c]) << " |";
    for (const auto& p : kPairs) {
      const std::string pair = std::string(p[0]) + "_" + p[1] + "_";
      o << " " << psnr_text(std::stod(v(pair + "psnr_db")), "%.2f") << " | "
        << fmt("%.4f", std::stod(v(pair + "ssim"))) << " | " << v(pair + "max_error") << " |";
    }
    o << " " << v("fixed_rays") << " | " << per_model("samples", nullptr) << " | "
      << per_model("terminated_rays", nullptr) << " | " << per_model("wall_seconds", "%.3f")
      << " |\n";
  }
  return o.str();
}

// PSNR of fixed-float and float-exact per point, grouped by the first swept key; points are
// labelled by the other keys that vary among the rows.
std::string psnr_chart(const Table& t) {
  const std::size_t group_col = 1;
  std::vector<std::size_t> label_cols = varying_key_columns(t);
  std::erase(label_cols, group_col);
  BarChart chart;
  chart.title = "PSNR per point" +
                (t.rows.empty() ? std::string() : ": " + t.rows.front()[0]);
  chart.y_label = "PSNR (dB)";
  chart.series = {"fixed vs float (arithmetic)", "float vs exact (approximations)"};
  std::vector<std::string> label_names;
  for (std::size_t c : label_cols) label_names.push_back(t.columns[c]);
  chart.x_label = "points: " + (label_names.empty() ? "-" : join(label_names, " / ")) +
                  ", grouped by " + t.columns[group_col];
  for (const Row& r : t.rows) {
    const std::string group = t.columns[group_col] + "=" + r[group_col];
    auto g = std::find_if(chart.groups.begin(), chart.groups.end(),
                          [&](const ChartGroup& x) { return x.label == group; });
    if (g == chart.groups.end()) g = chart.groups.insert(chart.groups.end(), {group, {}});
    ChartPoint p;
    std::vector<std::string> label;
    for (std::size_t c : label_cols) label.push_back(r[c]);
    p.label = join(label, " ");
    p.values = {std::stod(r[t.col("fixed_float_psnr_db")]),
                std::stod(r[t.col("float_exact_psnr_db")])};
    g->points.push_back(std::move(p));
  }
  return svg_bar_chart(chart);
}

// ---------------------------------------------------------------------------------------------

// On a terminal, one stderr line that each call overwrites; cleared before a result line.
void progress(int done, int total, const char* model) {
  if (!isatty(STDERR_FILENO)) return;
  if (model)
    std::fprintf(stderr, "\r\033[Ksweep: %d/%d points, rendering %s", done, total, model);
  else
    std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
}

}  // namespace

int run_sweep(const SweepArgs& args) {
  std::vector<Axis> axes;
  for (const std::string& s : args.sets) {
    axes.push_back(parse_set(s));
    for (std::size_t i = 0; i + 1 < axes.size(); ++i)
      if (axes[i].key == axes.back().key)
        throw Error("--set " + axes.back().key + ": the key is given twice");
  }
  const std::vector<Point> points = make_points(axes, args.scene);
  if (!points.empty() && points.front().scene.surface)
    throw Error(args.scene + ": sweep takes volume scenes only so far");
  check_writable_location(args.csv, "table");
  check_writable_location(args.markdown, "markdown table");
  check_writable_location(args.plot, "chart");

  Table table;
  table.columns.push_back("scene");
  for (const Axis& a : axes) table.columns.push_back(a.key);
  table.n_keys = table.columns.size();
  for (const std::string& c : figure_columns()) table.columns.push_back(c);
  const bool resume = !args.csv.empty() && fs::exists(args.csv) && fs::file_size(args.csv) > 0;
  if (resume) table.rows = read_csv(args.csv, table.columns);
  std::set<std::string> done;
  for (const Row& r : table.rows) done.insert(Table::id(r, table.n_keys));

  const std::string scene_name = fs::path(args.scene).stem().string();
  std::vector<const Point*> todo;
  for (const Point& p : points) {
    Row key{scene_name};
    key.insert(key.end(), p.values.begin(), p.values.end());
    if (done.count(Table::id(key, table.n_keys)))
      std::printf("skip %s (already in %s)\n", describe(axes, p.values).c_str(), args.csv.c_str());
    else
      todo.push_back(&p);
  }
  std::fflush(stdout);

  std::ofstream csv;
  std::optional<Volume> volume;
  std::string volume_key;
  int finished = 0;
  for (const Point* p : todo) {
    if (!volume || volume_key != p->volume_key) {
      volume = load_scene_volume(p->scene);
      volume_key = p->volume_key;
    }
    const Formats formats = load_formats(config_file(p->config));
    std::map<std::string, RenderResult> results;
    for (const char* m : kModels) {
      progress(finished, static_cast<int>(todo.size()), m);
      results[m] = run_model(m, p->scene, *volume, formats, {});
    }
    Row row{scene_name};
    row.insert(row.end(), p->values.begin(), p->values.end());
    std::vector<double> psnr;
    for (const auto& pair : kPairs) {
      const ImageDifference d = compare_images(results[pair[0]].image, results[pair[1]].image);
      psnr.push_back(d.psnr_db);
      row.insert(row.end(), {psnr_text(d.psnr_db, "%.4f"), fmt("%.6f", d.ssim),
                             std::to_string(d.max_error)});
    }
    for (const char* m : kModels) {
      const RenderStats& s = results[m].stats;
      row.insert(row.end(), {std::to_string(s.samples), std::to_string(s.rays),
                             std::to_string(s.terminated_rays), fmt("%.4f", s.wall_seconds)});
    }
    if (!args.csv.empty()) {
      if (!csv.is_open()) {  // created with the first finished point, so errors leave no file
        csv.open(args.csv, std::ios::app);
        if (!resume) csv << csv_line(table.columns);
      }
      csv << csv_line(row) << std::flush;
      if (!csv) throw Error(args.csv + ": cannot write");
    }
    table.rows.push_back(row);
    ++finished;
    progress(finished, static_cast<int>(todo.size()), nullptr);
    std::printf("%s: PSNR fixed-float %s, float-exact %s, fixed-exact %s dB\n",
                describe(axes, p->values).c_str(), psnr_text(psnr[0], "%.2f").c_str(),
                psnr_text(psnr[1], "%.2f").c_str(), psnr_text(psnr[2], "%.2f").c_str());
    std::fflush(stdout);
  }
  if (!args.markdown.empty()) write_file(args.markdown, markdown_table(table));
  if (!args.plot.empty()) write_file(args.plot, psnr_chart(table));
  return 0;
}

}  // namespace dmvr
