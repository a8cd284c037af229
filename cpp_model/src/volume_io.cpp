// Volume loaders. Each format's parser turns its header into one RawLayout; read_samples() is the
// only code that touches sample bytes, so size checks, endianness, signedness and error wording
// are the same for all formats.
#include "dmvr/volume_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <new>
#include <optional>
#include <span>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "dmvr/error.h"

namespace dmvr {
namespace {

namespace fs = std::filesystem;

enum class SampleType { uint8, int8, uint16, int16 };

int sample_bytes(SampleType type) {
  return type == SampleType::uint8 || type == SampleType::int8 ? 1 : 2;
}
bool sample_is_signed(SampleType type) {
  return type == SampleType::int8 || type == SampleType::int16;
}
const char* sample_type_name(SampleType type) {
  switch (type) {
    case SampleType::uint8:
      return "uint8";
    case SampleType::int8:
      return "int8";
    case SampleType::uint16:
      return "uint16";
    case SampleType::int16:
      return "int16";
  }
  return "?";
}

// How the length of the sample bytes must relate to what the sizes need.
enum class DataExtent {
  exact,     // the samples run to the end of the file; extra bytes mean the sizes are wrong
  at_least,  // more sections may follow the samples (VTK)
  at_end,    // the samples are the file's last bytes (NRRD byte skip -1, MetaImage HeaderSize -1)
};

// Everything read_samples() needs, as one format's header describes it.
struct RawLayout {
  glm::ivec3 dims{0, 0, 0};
  glm::dvec3 spacing{1.0, 1.0, 1.0};
  SampleType type = SampleType::uint8;
  bool big_endian = false;
  fs::path data_path;             // the file holding the samples (possibly the header itself)
  std::string data_label;         // how messages name the samples: "neghip.raw"
  std::uint64_t data_offset = 0;  // byte of the first sample (unused for at_end)
  std::uint64_t skipped = 0;      // bytes the header says to skip before the samples (messages)
  DataExtent extent = DataExtent::exact;
};

[[noreturn]] void fail(const fs::path& file, const std::string& problem) {
  throw Error(file.string() + ": " + problem);
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

// Header text quoted in a message, shortened and with unprintable bytes shown as '?': a binary
// file read as text has long "lines" of anything.
std::string excerpt(std::string_view text) {
  constexpr std::size_t kMaxShown = 60;
  std::string shown = "'";
  for (char c : text.substr(0, kMaxShown)) {
    shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return shown + (text.size() > kMaxShown ? "...'" : "'");
}

// Parses the whole token as T; a partial parse ("12abc") is an error, not 12.
template <typename T>
T parse_number(std::string_view token, const fs::path& file, std::string_view field) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  // from_chars rejects the plus sign that some writers emit ("4.0e+000" is fine as it is).
  if (first != last && *first == '+' && (last - first == 1 || first[1] != '-')) ++first;
  T value{};
  const auto [end, ec] = std::from_chars(first, last, value);
  const std::string where = std::string(field) + ": " + excerpt(token);
  if (ec == std::errc::result_out_of_range) fail(file, where + " is out of range");
  if (ec != std::errc{} || end != last || first == last) fail(file, where + " is not a number");
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) fail(file, where + " is not a finite number");
  }
  return value;
}

template <typename T>
std::vector<T> parse_numbers(std::string_view text, std::size_t expected, const fs::path& file,
                             std::string_view field) {
  const std::vector<std::string_view> words = split_words(text);
  if (words.size() != expected) {
    fail(file, std::string(field) + ": " + excerpt(text) + " has " + std::to_string(words.size()) +
                   " values, expected " + std::to_string(expected));
  }
  std::vector<T> values;
  for (std::string_view word : words) values.push_back(parse_number<T>(word, file, field));
  return values;
}

glm::ivec3 parse_dims(std::string_view text, const fs::path& file, const std::string& field) {
  const std::vector<int> sizes = parse_numbers<int>(text, 3, file, field);
  const glm::ivec3 dims{sizes[0], sizes[1], sizes[2]};
  checked_voxel_count(dims, file.string() + ": " + field);
  return dims;
}

glm::dvec3 parse_spacing(std::string_view text, const fs::path& file, const std::string& field) {
  const std::vector<double> values = parse_numbers<double>(text, 3, file, field);
  for (double value : values) {
    if (value <= 0.0) fail(file, field + ": " + excerpt(text) + " must all be positive");
  }
  return {values[0], values[1], values[2]};
}

// Shortest text that reads back as the same double: "0.7", not "0.700000".
std::string number_text(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

// Rotated or permuted axes would need resampling; dmvr keeps voxel index space axis-aligned.
// Returns the axis lengths (the spacing); a direction's sign (a mirrored axis) is ignored like
// the origin is.
glm::dvec3 axis_aligned_spacing(const std::array<glm::dvec3, 3>& axes, const fs::path& file,
                                const std::string& field) {
  glm::dvec3 spacing{};
  for (int axis = 0; axis < 3; ++axis) {
    const glm::dvec3& v = axes[axis];
    const double length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    std::string vector_text = "(";
    vector_text.append(number_text(v.x)).append(",").append(number_text(v.y)).append(",");
    vector_text.append(number_text(v.z)).append(")");
    if (length == 0.0) {
      fail(file, field + ": axis " + std::to_string(axis) + " " + vector_text + " has length 0");
    }
    for (int other = 0; other < 3; ++other) {
      if (other != axis && std::abs(v[other]) > 1e-6 * length) {
        fail(file, field + ": axis " + std::to_string(axis) + " is " + vector_text +
                       "; rotated axes are not supported, only axis-aligned ones");
      }
    }
    spacing[axis] = length;
  }
  return spacing;
}

struct TypeName {
  std::string_view name;
  SampleType type;
};

SampleType lookup_type(std::span<const TypeName> table, std::string_view name, const fs::path& file,
                       const std::string& field, const std::string& accepted) {
  for (const TypeName& entry : table) {
    if (entry.name == name) return entry.type;
  }
  fail(file, field + " " + excerpt(name) + " is not supported; dmvr reads " + accepted);
}

// A header file opened for reading as text lines; binary mode so tellg() is a byte offset.
std::ifstream open_header(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "file not found");
  if (fs::is_directory(path, ec)) fail(path, "is a directory, not a volume file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened for reading");
  return in;
}

bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

// The byte after the last line read: where data embedded in the header file starts.
std::uint64_t data_start(std::ifstream& in, const fs::path& path) {
  if (in.eof()) {  // the header ended without a newline: no bytes follow it
    std::error_code ec;
    return fs::file_size(path, ec);
  }
  return static_cast<std::uint64_t>(in.tellg());
}

fs::path resolve_data_file(const fs::path& header, std::string_view name) {
  const fs::path data(name);
  return data.is_absolute() ? data : header.parent_path() / data;
}

// The one reader of sample bytes: checks the data's length against the sizes, converts byte
// order and signedness, and only then builds the volume.
Volume read_samples(const fs::path& header, const RawLayout& layout) {
  const std::size_t count = checked_voxel_count(layout.dims, header.string() + ": sizes");
  const int bytes_per_sample = sample_bytes(layout.type);
  const std::uint64_t needed = static_cast<std::uint64_t>(count) * bytes_per_sample;

  std::error_code ec;
  if (!fs::is_regular_file(layout.data_path, ec)) {
    fail(header, "data file '" + layout.data_label + "' not found (looked for " +
                     layout.data_path.string() + ")");
  }
  const std::uint64_t file_size = fs::file_size(layout.data_path, ec);
  if (ec) fail(header, "cannot read data file '" + layout.data_label + "': " + ec.message());

  std::uint64_t offset = layout.data_offset;
  if (layout.extent == DataExtent::at_end) offset = file_size >= needed ? file_size - needed : 0;
  const std::uint64_t available = file_size > offset ? file_size - offset : 0;
  const std::string sizes_need =
      "sizes " + dims_text(layout.dims) + " (" + sample_type_name(layout.type) + ") need " +
      std::to_string(needed) + " bytes, " + layout.data_label + " has " +
      std::to_string(available) +
      (layout.skipped > 0 ? " after skipping " + std::to_string(layout.skipped) + " bytes" : "");
  if (available < needed) fail(header, "data is truncated: " + sizes_need);
  if (layout.extent == DataExtent::exact && available > needed) {
    fail(header, "header sizes disagree with the data: " + sizes_need);
  }

  std::vector<unsigned char> raw;
  Volume volume;
  try {
    raw.resize(needed);
    volume.voxels.resize(count);
  } catch (const std::bad_alloc&) {
    fail(header, "not enough memory for " + std::to_string(count) + " voxels");
  }
  std::ifstream in(layout.data_path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(needed));
  if (!in || static_cast<std::uint64_t>(in.gcount()) != needed) {
    fail(header,
         "reading " + std::to_string(needed) + " bytes from '" + layout.data_label + "' failed");
  }

  const bool is_signed = sample_is_signed(layout.type);
  for (std::size_t i = 0; i < count; ++i) {
    int value;
    if (bytes_per_sample == 1) {
      value = is_signed ? static_cast<int>(static_cast<int8_t>(raw[i])) : raw[i];
    } else {
      const unsigned first = raw[2 * i], second = raw[2 * i + 1];
      const auto bits =
          static_cast<uint16_t>(layout.big_endian ? (first << 8) | second : (second << 8) | first);
      value = is_signed ? static_cast<int>(static_cast<int16_t>(bits)) : bits;
    }
    if (value < 0) {
      const std::size_t nx = layout.dims.x, ny = layout.dims.y;
      fail(header, "voxel (" + std::to_string(i % nx) + "," + std::to_string(i / nx % ny) + "," +
                       std::to_string(i / (nx * ny)) + ") is " + std::to_string(value) +
                       "; dmvr needs non-negative stored values");
    }
    volume.voxels[i] = static_cast<uint16_t>(value);
  }
  volume.dims = layout.dims;
  volume.spacing = layout.spacing;
  volume.bits = 8 * bytes_per_sample;
  volume.name = header.filename().string();
  return volume;
}

// ---------------------------------------------------------------------------------------------
// NRRD: "field: value" lines after the NRRD000<n> magic; attached data follows a blank line.

constexpr TypeName kNrrdTypes[] = {
    {"uchar", SampleType::uint8},
    {"unsigned char", SampleType::uint8},
    {"uint8", SampleType::uint8},
    {"uint8_t", SampleType::uint8},
    {"char", SampleType::int8},
    {"signed char", SampleType::int8},
    {"int8", SampleType::int8},
    {"int8_t", SampleType::int8},
    {"ushort", SampleType::uint16},
    {"unsigned short", SampleType::uint16},
    {"uint16", SampleType::uint16},
    {"unsigned short int", SampleType::uint16},
    {"uint16_t", SampleType::uint16},
    {"short", SampleType::int16},
    {"short int", SampleType::int16},
    {"int16", SampleType::int16},
    {"signed short", SampleType::int16},
    {"int16_t", SampleType::int16},
    {"signed short int", SampleType::int16},
};

// NRRD spells some field names with or without spaces ("data file", "datafile").
std::string nrrd_field_key(std::string_view name) {
  std::string key;
  for (char c : lower(trim(name))) {
    if (!is_space(c)) key += c;
  }
  return key;
}

std::array<glm::dvec3, 3> parse_space_directions(std::string_view text, const fs::path& file) {
  const std::string field = "space directions";
  std::vector<glm::dvec3> axes;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i == text.size()) break;
    if (text.substr(i, 4) == "none") {
      fail(file, field + ": axis " + std::to_string(axes.size()) +
                     " is 'none'; dmvr needs three spatial axes");
    }
    const std::size_t close = text.find(')', i);
    if (text[i] != '(' || close == std::string_view::npos) {
      fail(file, field + ": " + excerpt(text) + " is not a list of vectors like (1,0,0)");
    }
    std::vector<double> components;
    std::string_view inside = text.substr(i + 1, close - i - 1);
    while (true) {
      const std::size_t comma = inside.find(',');
      components.push_back(parse_number<double>(trim(inside.substr(0, comma)), file, field));
      if (comma == std::string_view::npos) break;
      inside.remove_prefix(comma + 1);
    }
    if (components.size() != 3) {
      fail(file, field + ": " + excerpt(text.substr(i, close - i + 1)) + " is not a 3-vector");
    }
    axes.push_back({components[0], components[1], components[2]});
    i = close + 1;
  }
  if (axes.size() != 3) {
    fail(file, field + ": " + excerpt(text) + " has " + std::to_string(axes.size()) +
                   " vectors, expected 3");
  }
  return {axes[0], axes[1], axes[2]};
}

Volume load_nrrd(const fs::path& path) {
  std::ifstream in = open_header(path);
  std::string line;
  if (!read_line(in, line) || !line.starts_with("NRRD")) {
    fail(path,
         "not a NRRD file: the first line must be the magic NRRD000<n>, not " + excerpt(line));
  }
  std::map<std::string, std::string> fields;  // nrrd_field_key() -> value
  bool blank_line_seen = false;
  int line_number = 1;
  while (read_line(in, line)) {
    ++line_number;
    if (trim(line).empty()) {
      blank_line_seen = true;  // the header ends here; attached data follows
      break;
    }
    if (line.front() == '#') continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) {
      fail(path, "line " + std::to_string(line_number) + " " + excerpt(line) +
                     " is not a 'field: value' line");
    }
    if (colon + 1 < line.size() && line[colon + 1] == '=') continue;  // key:=value metadata
    const std::string key = nrrd_field_key(std::string_view(line).substr(0, colon));
    if (!fields.emplace(key, std::string(trim(std::string_view(line).substr(colon + 1)))).second) {
      fail(path, "field '" + line.substr(0, colon) + ":' appears twice");
    }
    if (key == "datafile" && fields[key].starts_with("LIST")) {
      fail(path, "data file: LIST (several data files) is not supported, only one data file");
    }
  }
  const std::uint64_t after_header = blank_line_seen ? data_start(in, path) : 0;

  auto optional = [&](const std::string& field) -> const std::string* {
    const auto found = fields.find(nrrd_field_key(field));
    return found == fields.end() ? nullptr : &found->second;
  };
  auto require = [&](const std::string& field) -> const std::string& {
    const std::string* value = optional(field);
    if (!value) fail(path, "missing required field '" + field + ":'");
    return *value;
  };

  RawLayout layout;
  // Type names may be written with runs of spaces ("unsigned  char").
  std::string type_name;
  for (std::string_view word : split_words(require("type"))) {
    if (!type_name.empty()) type_name += ' ';
    type_name += lower(word);
  }
  layout.type = lookup_type(kNrrdTypes, type_name, path, "type",
                            "uchar, char, ushort, short and their synonyms (8- and 16-bit "
                            "integers)");

  const std::string& dimension_text = require("dimension");
  const auto dimension = parse_number<std::int64_t>(trim(dimension_text), path, "dimension");
  if (dimension != 3) {
    fail(path, "dimension: " + std::to_string(dimension) +
                   " is not supported; dmvr needs dimension: 3 (an axis may have size 1)");
  }
  layout.dims = parse_dims(require("sizes"), path, "sizes");

  const std::string encoding = lower(require("encoding"));
  if (encoding != "raw") fail(path, "encoding " + encoding + " is not supported, only raw");

  if (sample_bytes(layout.type) > 1) {
    const std::string endian = lower(require("endian"));
    if (endian != "little" && endian != "big") {
      fail(path, "endian: " + excerpt(endian) + " must be little or big");
    }
    layout.big_endian = endian == "big";
  }

  const std::string* spacings = optional("spacings");
  const std::string* directions = optional("space directions");
  if (spacings && directions) {
    fail(path, "both 'spacings:' and 'space directions:' are given; NRRD allows only one");
  }
  if (spacings) layout.spacing = parse_spacing(*spacings, path, "spacings");
  if (directions) {
    layout.spacing =
        axis_aligned_spacing(parse_space_directions(*directions, path), path, "space directions");
  }

  if (const std::string* line_skip = optional("line skip")) {
    if (parse_number<std::int64_t>(*line_skip, path, "line skip") != 0) {
      fail(path, "line skip is not supported; use byte skip");
    }
  }
  std::int64_t byte_skip = 0;
  if (const std::string* skip = optional("byte skip")) {
    byte_skip = parse_number<std::int64_t>(*skip, path, "byte skip");
    if (byte_skip < -1) {
      fail(path, "byte skip: " + std::to_string(byte_skip) +
                     " is invalid; it must be non-negative (or -1: data at the end of the file)");
    }
  }
  layout.extent = byte_skip == -1 ? DataExtent::at_end : DataExtent::exact;
  layout.skipped = static_cast<std::uint64_t>(std::max<std::int64_t>(byte_skip, 0));

  if (const std::string* data_file = optional("data file")) {
    const std::vector<std::string_view> words = split_words(*data_file);
    if (words.empty()) fail(path, "data file: the field is empty");
    if (words.size() >= 4 && words[0].find('%') != std::string_view::npos) {
      fail(path, "data file: a numbered series of data files is not supported, only one file");
    }
    layout.data_path = resolve_data_file(path, *data_file);
    layout.data_label = *data_file;
    layout.data_offset = layout.skipped;
  } else if (lower(path.extension().string()) == ".nhdr") {
    fail(path, "missing required field 'data file:' (a detached .nhdr header names its data)");
  } else if (!blank_line_seen) {
    fail(path, "missing data: no blank line ends the header and no 'data file:' names the data");
  } else {
    layout.data_path = path;
    layout.data_label = "the data after the header";
    layout.data_offset = after_header + layout.skipped;
  }
  return read_samples(path, layout);
}

// ---------------------------------------------------------------------------------------------
// MetaImage: "Key = Value" lines; ElementDataFile is the last key (LOCAL: the data follows it).

constexpr TypeName kMetaImageTypes[] = {
    {"MET_UCHAR", SampleType::uint8},
    {"MET_CHAR", SampleType::int8},
    {"MET_USHORT", SampleType::uint16},
    {"MET_SHORT", SampleType::int16},
};

bool parse_bool(std::string_view text, const fs::path& file, const std::string& field) {
  const std::string value = lower(trim(text));
  if (value == "true" || value == "1") return true;
  if (value == "false" || value == "0") return false;
  fail(file, field + " = " + excerpt(text) + " must be True or False");
}

Volume load_metaimage(const fs::path& path) {
  std::ifstream in = open_header(path);
  std::map<std::string, std::string> fields;  // lower-case key -> value
  std::string line;
  int line_number = 0;
  bool data_file_seen = false;
  while (!data_file_seen && read_line(in, line)) {
    ++line_number;
    if (trim(line).empty()) continue;
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) {
      fail(path, "line " + std::to_string(line_number) + " " + excerpt(line) +
                     " is not a 'Key = Value' line");
    }
    const std::string key(trim(std::string_view(line).substr(0, equals)));
    const std::string value(trim(std::string_view(line).substr(equals + 1)));
    fields[lower(key)] = value;
    data_file_seen = lower(key) == "elementdatafile";
  }
  const std::uint64_t after_header = data_file_seen ? data_start(in, path) : 0;

  auto optional = [&](const std::string& key) -> const std::string* {
    const auto found = fields.find(lower(key));
    return found == fields.end() ? nullptr : &found->second;
  };
  auto require = [&](const std::string& key) -> const std::string& {
    const std::string* value = optional(key);
    if (!value) fail(path, "missing required key '" + key + "'");
    return *value;
  };

  if (const std::string* object = optional("ObjectType"); object && lower(*object) != "image") {
    fail(path, "ObjectType = " + excerpt(*object) + " is not supported; dmvr reads Image");
  }
  const auto ndims = parse_number<std::int64_t>(require("NDims"), path, "NDims");
  if (ndims != 3) {
    fail(path, "NDims = " + std::to_string(ndims) +
                   " is not supported; dmvr needs NDims = 3 (an axis may have size 1)");
  }
  RawLayout layout;
  layout.dims = parse_dims(require("DimSize"), path, "DimSize");
  std::string type_name = std::string(trim(require("ElementType")));
  std::transform(type_name.begin(), type_name.end(), type_name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  layout.type = lookup_type(kMetaImageTypes, type_name, path, "ElementType",
                            "MET_UCHAR, MET_CHAR, MET_USHORT and MET_SHORT");
  if (const std::string* channels = optional("ElementNumberOfChannels")) {
    if (parse_number<std::int64_t>(*channels, path, "ElementNumberOfChannels") != 1) {
      fail(path, "ElementNumberOfChannels = " + *channels + " is not supported, only 1");
    }
  }
  if (const std::string* spacing = optional("ElementSpacing")) {
    layout.spacing = parse_spacing(*spacing, path, "ElementSpacing");
  } else if (const std::string* size = optional("ElementSize")) {
    layout.spacing = parse_spacing(*size, path, "ElementSize");
  }
  if (const std::string* matrix = optional("TransformMatrix")) {
    const std::vector<double> m = parse_numbers<double>(*matrix, 9, path, "TransformMatrix");
    axis_aligned_spacing(
        {glm::dvec3{m[0], m[1], m[2]}, glm::dvec3{m[3], m[4], m[5]}, glm::dvec3{m[6], m[7], m[8]}},
        path, "TransformMatrix");
  }

  const std::string* msb_binary = optional("BinaryDataByteOrderMSB");
  const std::string* msb_element = optional("ElementByteOrderMSB");
  if (msb_binary) layout.big_endian = parse_bool(*msb_binary, path, "BinaryDataByteOrderMSB");
  if (msb_element) {
    const bool big = parse_bool(*msb_element, path, "ElementByteOrderMSB");
    if (msb_binary && big != layout.big_endian) {
      fail(path, "BinaryDataByteOrderMSB and ElementByteOrderMSB disagree");
    }
    layout.big_endian = big;
  }
  if (const std::string* binary = optional("BinaryData");
      binary && !parse_bool(*binary, path, "BinaryData")) {
    fail(path, "BinaryData = False (text samples) is not supported, only binary raw data");
  }
  if (const std::string* compressed = optional("CompressedData");
      compressed && parse_bool(*compressed, path, "CompressedData")) {
    fail(path, "CompressedData = True is not supported, only raw data");
  }
  std::int64_t header_size = 0;
  if (const std::string* size = optional("HeaderSize")) {
    header_size = parse_number<std::int64_t>(*size, path, "HeaderSize");
    if (header_size < -1) {
      fail(path, "HeaderSize = " + std::to_string(header_size) +
                     " is invalid; it must be non-negative or -1 (data at the end of the file)");
    }
  }

  const std::string& data_file = require("ElementDataFile");
  if (lower(data_file) == "local") {
    layout.data_path = path;
    layout.data_label = "the data after the header";
    layout.data_offset = after_header;
    layout.extent = DataExtent::exact;
  } else {
    if (lower(data_file).starts_with("list") ||
        (split_words(data_file).size() >= 4 && data_file.find('%') != std::string::npos)) {
      fail(path, "ElementDataFile = " + excerpt(data_file) +
                     ": a series of data files is not supported, only one file or LOCAL");
    }
    layout.data_path = resolve_data_file(path, data_file);
    layout.data_label = data_file;
    layout.skipped = static_cast<std::uint64_t>(std::max<std::int64_t>(header_size, 0));
    layout.data_offset = layout.skipped;
    layout.extent = header_size == -1 ? DataExtent::at_end : DataExtent::exact;
  }
  return read_samples(path, layout);
}

// ---------------------------------------------------------------------------------------------
// VTK legacy: version line, title, BINARY, DATASET STRUCTURED_POINTS, geometry, POINT_DATA,
// SCALARS, LOOKUP_TABLE, then big-endian samples (further sections may follow them).

constexpr TypeName kVtkTypes[] = {
    {"unsigned_char", SampleType::uint8}, {"char", SampleType::int8},
    {"signed_char", SampleType::int8},    {"unsigned_short", SampleType::uint16},
    {"short", SampleType::int16},
};

Volume load_vtk(const fs::path& path) {
  std::ifstream in = open_header(path);
  std::string line;
  if (!read_line(in, line) || !lower(line).starts_with("# vtk datafile version")) {
    fail(path, "not a VTK legacy file: the first line must be '# vtk DataFile Version x.x', not " +
                   excerpt(line));
  }
  std::string title, format;
  if (!read_line(in, title) || !read_line(in, format)) {
    fail(path, "the header is truncated before the ASCII/BINARY line");
  }
  const std::string format_word = lower(trim(format));
  if (format_word == "ascii") {
    fail(path, "ASCII VTK files are not supported; dmvr reads BINARY legacy files");
  }
  if (format_word != "binary") {
    fail(path, "the third line " + excerpt(format) + " must be BINARY (or ASCII)");
  }

  RawLayout layout;
  layout.big_endian = true;  // the legacy format's binary byte order
  layout.extent = DataExtent::at_least;
  bool dataset_seen = false, dims_seen = false, lookup_table_seen = false;
  std::optional<std::int64_t> point_count;
  std::optional<std::string> scalars_line;
  while (!lookup_table_seen && read_line(in, line)) {
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty()) continue;
    const std::string keyword = lower(words[0]);
    const std::string rest(trim(std::string_view(line).substr(words[0].size())));
    if (scalars_line) {  // the line after SCALARS must name the lookup table
      if (keyword != "lookup_table") {
        fail(path, "SCALARS must be followed by a LOOKUP_TABLE line, not " + excerpt(line));
      }
      lookup_table_seen = true;
    } else if (keyword == "dataset") {
      if (lower(rest) != "structured_points") {
        fail(path, "DATASET " + rest + " is not supported; dmvr reads STRUCTURED_POINTS");
      }
      dataset_seen = true;
    } else if (keyword == "dimensions") {
      layout.dims = parse_dims(rest, path, "DIMENSIONS");
      dims_seen = true;
    } else if (keyword == "spacing" || keyword == "aspect_ratio") {
      layout.spacing = parse_spacing(rest, path, std::string(words[0]));
    } else if (keyword == "origin") {
      // World space starts at voxel (0,0,0) in dmvr (DESIGN §6): the origin is not needed.
    } else if (keyword == "point_data") {
      point_count = parse_number<std::int64_t>(rest, path, "POINT_DATA");
    } else if (keyword == "scalars") {
      if (!point_count) fail(path, "SCALARS comes before POINT_DATA");
      if (words.size() < 3 || words.size() > 4) {
        fail(path, excerpt(line) + " must be 'SCALARS name type [components]'");
      }
      layout.type = lookup_type(kVtkTypes, lower(words[2]), path, "SCALARS type",
                                "unsigned_char, char, unsigned_short and short");
      if (words.size() == 4 && parse_number<std::int64_t>(words[3], path, "SCALARS") != 1) {
        fail(path,
             "SCALARS with " + std::string(words[3]) + " components is not supported, only 1");
      }
      scalars_line = line;
    } else if (keyword == "cell_data" || keyword == "field" || keyword == "vectors" ||
               keyword == "normals" || keyword == "tensors" || keyword == "color_scalars" ||
               keyword == "texture_coordinates") {
      fail(path, std::string(words[0]) +
                     " before the point SCALARS is not supported; dmvr reads one SCALARS array");
    } else {
      fail(path, "unexpected line " + excerpt(line) + " in a structured points header");
    }
  }
  if (!dataset_seen) fail(path, "missing required line 'DATASET STRUCTURED_POINTS'");
  if (!dims_seen) fail(path, "missing required line 'DIMENSIONS nx ny nz'");
  if (!point_count) fail(path, "missing required line 'POINT_DATA n'");
  if (!scalars_line) fail(path, "missing required line 'SCALARS name type'");
  if (!lookup_table_seen) fail(path, "missing required line 'LOOKUP_TABLE' after SCALARS");
  const std::size_t count = checked_voxel_count(layout.dims, path.string() + ": DIMENSIONS");
  if (*point_count < 0 || static_cast<std::uint64_t>(*point_count) != count) {
    fail(path, "header sizes disagree with the data: POINT_DATA " + std::to_string(*point_count) +
                   " but DIMENSIONS " + dims_text(layout.dims) + " give " + std::to_string(count) +
                   " points");
  }
  layout.data_path = path;
  layout.data_label = "the data after the header";
  layout.data_offset = data_start(in, path);
  return read_samples(path, layout);
}

}  // namespace

std::size_t checked_voxel_count(glm::ivec3 dims, const std::string& context) {
  for (int axis = 0; axis < 3; ++axis) {
    if (dims[axis] < 1) {
      throw Error(context + " " + dims_text(dims) + " are invalid: every size must be at least 1");
    }
  }
  std::uint64_t count = 1;
  for (int axis = 0; axis < 3; ++axis) {
    const auto size = static_cast<std::uint64_t>(dims[axis]);
    if (count > kMaxVolumeVoxels / size) {  // count * size would exceed the cap (or overflow)
      throw Error(context + " " + dims_text(dims) + " are too large: more than " +
                  std::to_string(kMaxVolumeVoxels) + " voxels, the most dmvr handles");
    }
    count *= size;
  }
  return static_cast<std::size_t>(count);
}

std::string dims_text(glm::ivec3 dims) {
  return std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z);
}

Volume load_volume(const fs::path& path) {
  const std::string extension = lower(path.extension().string());
  if (extension == ".nhdr" || extension == ".nrrd") return load_nrrd(path);
  if (extension == ".mhd" || extension == ".mha") return load_metaimage(path);
  if (extension == ".vtk") return load_vtk(path);
  fail(path, "unknown volume file extension " +
                 (extension.empty() ? std::string("(none)") : excerpt(extension)) +
                 "; dmvr reads .nhdr, .nrrd, .mhd, .mha and .vtk");
}

}  // namespace dmvr
