// Volume loaders: the shared real data sets, small generated files in every format and byte
// order, and every kind of bad input (each must be a dmvr::Error naming the file and the problem).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dmvr/error.h"
#include "dmvr/volume.h"
#include "dmvr/volume_io.h"

namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;

const fs::path kVolumes = fs::path(DMVR_SHARED_DATA) / "volumes";

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out) << "cannot write " << path;
}

// Samples as the files store them; values may be negative for the signed types.
std::string encode(const std::vector<int>& values, int bytes_per_sample, bool big_endian) {
  std::string bytes;
  for (int value : values) {
    const auto bits = static_cast<uint16_t>(value);
    const auto low = static_cast<char>(bits & 0xff), high = static_cast<char>(bits >> 8);
    if (bytes_per_sample == 1) {
      bytes += low;
    } else if (big_endian) {
      bytes += high;
      bytes += low;
    } else {
      bytes += low;
      bytes += high;
    }
  }
  return bytes;
}

std::string encode(const dmvr::Volume& volume, bool big_endian) {
  return encode(std::vector<int>(volume.voxels.begin(), volume.voxels.end()), volume.bits / 8,
                big_endian);
}

// A small volume whose every voxel differs and whose 16-bit values use both bytes, so that a
// wrong byte order, axis order or offset shows.
dmvr::Volume reference_volume(int bits) {
  dmvr::Volume volume;
  volume.dims = {5, 4, 3};
  volume.spacing = {0.5, 1.25, 2.0};
  volume.bits = bits;
  for (std::size_t i = 0; i < volume.count(); ++i) {
    volume.voxels.push_back(
        static_cast<uint16_t>(bits == 8 ? (i * 37 + 11) % 256 : (i * 2741 + 300) % 65536));
  }
  return volume;
}

std::string dims_words(glm::ivec3 dims) {
  return std::to_string(dims.x) + " " + std::to_string(dims.y) + " " + std::to_string(dims.z);
}

// Headers of each format for a volume; the sample data is written separately.
std::string nrrd_header(const dmvr::Volume& v, bool big_endian, const std::string& data_file) {
  std::string header = "NRRD0004\n# written by test_volume_io\n";
  header += std::string("type: ") + (v.bits == 8 ? "uint8" : "uint16") + "\n";
  header += "dimension: 3\nsizes: " + dims_words(v.dims) + "\n";
  header += "spacings: " + std::to_string(v.spacing.x) + " " + std::to_string(v.spacing.y) + " " +
            std::to_string(v.spacing.z) + "\n";
  header += std::string("endian: ") + (big_endian ? "big" : "little") + "\nencoding: raw\n";
  if (!data_file.empty()) header += "data file: " + data_file + "\n";
  return header;
}

std::string mhd_header(const dmvr::Volume& v, bool big_endian, const std::string& data_file) {
  std::string header = "ObjectType = Image\nNDims = 3\nDimSize = " + dims_words(v.dims) + "\n";
  header += "ElementSpacing = " + std::to_string(v.spacing.x) + " " + std::to_string(v.spacing.y) +
            " " + std::to_string(v.spacing.z) + "\n";
  header += std::string("ElementType = ") + (v.bits == 8 ? "MET_UCHAR" : "MET_USHORT") + "\n";
  header += std::string("BinaryDataByteOrderMSB = ") + (big_endian ? "True" : "False") + "\n";
  header += "ElementDataFile = " + data_file + "\n";
  return header;
}

std::string vtk_file(const dmvr::Volume& v) {
  std::string file = "# vtk DataFile Version 3.0\ntest volume\nBINARY\n";
  file += "DATASET STRUCTURED_POINTS\nDIMENSIONS " + dims_words(v.dims) + "\n";
  file += "SPACING " + std::to_string(v.spacing.x) + " " + std::to_string(v.spacing.y) + " " +
          std::to_string(v.spacing.z) + "\nORIGIN 10 20 30\n";
  file += "POINT_DATA " + std::to_string(v.count()) + "\n";
  file += std::string("SCALARS density ") + (v.bits == 8 ? "unsigned_char" : "unsigned_short") +
          " 1\nLOOKUP_TABLE default\n";
  return file + encode(v, true) + "\n";
}

void expect_same_volume(const dmvr::Volume& expected, const dmvr::Volume& actual) {
  EXPECT_EQ(expected.dims, actual.dims);
  EXPECT_EQ(expected.bits, actual.bits);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(expected.spacing[axis], actual.spacing[axis], 1e-9) << "axis " << axis;
  }
  EXPECT_EQ(expected.voxels, actual.voxels);
}

// Each test gets its own directory under the system temp dir, removed afterwards.
class VolumeLoaderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test_name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::string safe_name;
    for (char c : test_name) safe_name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    dir_ = fs::temp_directory_path() /
           ("dmvr_volume_io_" + safe_name + "_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path write(const std::string& name, const std::string& bytes) {
    write_file(dir_ / name, bytes);
    return dir_ / name;
  }
  fs::path dir_;
};

// --- the shared real data sets ---------------------------------------------------------------

TEST(VolumeLoaderRealData, NeghipMatchesItsRawFile) {
  const dmvr::Volume volume = dmvr::load_volume(kVolumes / "neghip.nhdr");
  EXPECT_EQ(volume.dims, glm::ivec3(66, 66, 66));
  EXPECT_EQ(volume.bits, 8);
  EXPECT_EQ(volume.spacing, glm::dvec3(1.0, 1.0, 1.0));
  EXPECT_EQ(volume.name, "neghip.nhdr");
  const std::string raw = read_bytes(kVolumes / "neghip.raw");
  ASSERT_EQ(raw.size(), volume.voxels.size());
  uint64_t raw_sum = 0;
  for (char byte : raw) raw_sum += static_cast<unsigned char>(byte);
  EXPECT_EQ(std::accumulate(volume.voxels.begin(), volume.voxels.end(), uint64_t{0}), raw_sum);
  EXPECT_EQ(raw_sum, 4824177u);  // the file as shipped
  for (std::size_t i = 0; i < raw.size(); ++i) {
    ASSERT_EQ(volume.voxels[i], static_cast<unsigned char>(raw[i])) << "voxel " << i;
  }
  EXPECT_EQ(volume.at(20, 20, 20), 198);
  EXPECT_EQ(volume.at(10, 50, 33), 1);
  EXPECT_EQ(volume.at(31, 54, 7), 255);  // the first voxel at full scale
  EXPECT_EQ(volume.at(0, 0, 0), 0);
}

TEST(VolumeLoaderRealData, HeadsqIs16BitWithAnisotropicSpacing) {
  const dmvr::Volume volume = dmvr::load_volume(kVolumes / "headsq.nhdr");
  EXPECT_EQ(volume.dims, glm::ivec3(64, 64, 93));
  EXPECT_EQ(volume.bits, 16);
  EXPECT_DOUBLE_EQ(volume.spacing.x, 3.2);
  EXPECT_DOUBLE_EQ(volume.spacing.y, 3.2);
  EXPECT_DOUBLE_EQ(volume.spacing.z, 1.5);
  EXPECT_EQ(*std::max_element(volume.voxels.begin(), volume.voxels.end()), 3926);
  const std::string raw = read_bytes(kVolumes / "headsq.raw");
  ASSERT_EQ(raw.size(), 2 * volume.voxels.size());
  uint64_t raw_sum = 0;
  for (std::size_t i = 0; i < volume.voxels.size(); ++i) {
    const unsigned value = static_cast<unsigned char>(raw[2 * i]) |
                           static_cast<unsigned char>(raw[2 * i + 1]) << 8;  // little endian
    raw_sum += value;
    ASSERT_EQ(volume.voxels[i], value) << "voxel " << i;
  }
  EXPECT_EQ(raw_sum, 193392317u);
  EXPECT_EQ(volume.at(32, 32, 46), 669);
}

TEST(VolumeLoaderRealData, HeadMrMetaImage) {
  const dmvr::Volume volume = dmvr::load_volume(kVolumes / "HeadMRVolume.mhd");
  EXPECT_EQ(volume.dims, glm::ivec3(48, 62, 42));
  EXPECT_EQ(volume.bits, 8);
  EXPECT_EQ(volume.spacing, glm::dvec3(4.0, 4.0, 4.0));
  const std::string raw = read_bytes(kVolumes / "HeadMRVolume.raw");
  ASSERT_EQ(raw.size(), volume.voxels.size());
  uint64_t raw_sum = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    raw_sum += static_cast<unsigned char>(raw[i]);
    ASSERT_EQ(volume.voxels[i], static_cast<unsigned char>(raw[i])) << "voxel " << i;
  }
  EXPECT_EQ(raw_sum, 3058332u);
  EXPECT_EQ(volume.at(24, 31, 21), 79);
}

// --- generated files that must load ----------------------------------------------------------

TEST_F(VolumeLoaderFiles, AttachedNrrd) {
  for (int bits : {8, 16}) {
    const dmvr::Volume expected = reference_volume(bits);
    const fs::path file =
        write("attached.nrrd", nrrd_header(expected, false, "") + "\n" + encode(expected, false));
    expect_same_volume(expected, dmvr::load_volume(file));
  }
}

TEST_F(VolumeLoaderFiles, NrrdBigAndLittleEndianGiveTheSameVolume) {
  const dmvr::Volume expected = reference_volume(16);
  write("little.raw", encode(expected, false));
  write("big.raw", encode(expected, true));
  const dmvr::Volume little =
      dmvr::load_volume(write("little.nhdr", nrrd_header(expected, false, "little.raw")));
  const dmvr::Volume big =
      dmvr::load_volume(write("big.nhdr", nrrd_header(expected, true, "big.raw")));
  expect_same_volume(expected, little);
  expect_same_volume(little, big);
}

TEST_F(VolumeLoaderFiles, NrrdTypeNamesAndSynonyms) {
  const std::vector<std::pair<std::string, int>> types = {{"uchar", 8},
                                                          {"unsigned char", 8},
                                                          {"uint8", 8},
                                                          {"uint8_t", 8},
                                                          {"char", 8},
                                                          {"signed char", 8},
                                                          {"int8", 8},
                                                          {"int8_t", 8},
                                                          {"ushort", 16},
                                                          {"unsigned short", 16},
                                                          {"unsigned short int", 16},
                                                          {"uint16", 16},
                                                          {"uint16_t", 16},
                                                          {"short", 16},
                                                          {"short int", 16},
                                                          {"signed short", 16},
                                                          {"signed short int", 16},
                                                          {"int16", 16},
                                                          {"int16_t", 16}};
  const std::vector<int> values = {0, 1, 2, 3, 4, 5, 6, 7};  // non-negative: valid when signed
  for (const auto& [type, bits] : types) {
    write("v.raw", encode(values, bits / 8, true));
    const fs::path header = write("v.nhdr", "NRRD0005\ntype: " + type +
                                                "\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
                                                "encoding: raw\ndata file: v.raw\n");
    const dmvr::Volume volume = dmvr::load_volume(header);
    EXPECT_EQ(volume.bits, bits) << type;
    EXPECT_EQ(volume.voxels, std::vector<uint16_t>(values.begin(), values.end())) << type;
  }
}

TEST_F(VolumeLoaderFiles, NrrdSignedValuesAreStoredAsIs) {
  write("s.raw", encode({0, 127, 5, 32767}, 2, false));
  const dmvr::Volume volume =
      dmvr::load_volume(write("s.nhdr",
                              "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 1 1\nendian: little\n"
                              "encoding: raw\ndata file: s.raw\n"));
  EXPECT_EQ(volume.bits, 16);
  EXPECT_EQ(volume.voxels, (std::vector<uint16_t>{0, 127, 5, 32767}));
}

TEST_F(VolumeLoaderFiles, NrrdSpaceDirectionsGiveSpacing) {
  write("d.raw", std::string(8, '\x07'));
  const dmvr::Volume volume = dmvr::load_volume(
      write("d.nhdr",
            "NRRD0005\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspace: left-posterior-superior\n"
            "space directions: (-0.5,0,0) (0,2,0) (0, 0, 3.5)\nspace origin: (1,2,3)\n"
            "encoding: raw\ndata file: d.raw\n"));
  EXPECT_EQ(volume.spacing, glm::dvec3(0.5, 2.0, 3.5));  // a mirrored axis keeps its length
}

TEST_F(VolumeLoaderFiles, NrrdByteSkipCommentsKeyValuesAndCrLf) {
  const dmvr::Volume expected = reference_volume(16);
  write("skip.raw", "16 header bytes!" + encode(expected, false));
  std::string header =
      nrrd_header(expected, false, "skip.raw") +
      "byte skip: 16\nkey:=value: with a colon\n# a comment\nlabels: \"x\" \"y\" \"z\"\n";
  std::string crlf;
  for (char c : header) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  expect_same_volume(expected, dmvr::load_volume(write("skip.nhdr", crlf)));
  // byte skip -1: the samples are the last bytes of the file, whatever precedes them.
  write("tail.raw", "anything" + encode(expected, false));
  expect_same_volume(
      expected, dmvr::load_volume(write(
                    "tail.nhdr", nrrd_header(expected, false, "tail.raw") + "byte skip: -1\n")));
}

TEST_F(VolumeLoaderFiles, NrrdDataFileInASubdirectoryAndTheDatafileSpelling) {
  const dmvr::Volume expected = reference_volume(8);
  fs::create_directories(dir_ / "parts");
  write("parts/sub.raw", encode(expected, false));
  std::string header = nrrd_header(expected, false, "");
  header += "datafile: parts/sub.raw\n";
  expect_same_volume(expected, dmvr::load_volume(write("sub.nhdr", header)));
}

TEST_F(VolumeLoaderFiles, AxesOfSizeOne) {
  write("line.raw", encode({1, 2, 3, 4, 5}, 1, false));
  const dmvr::Volume volume =
      dmvr::load_volume(write("line.nhdr",
                              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 5 1\nencoding: raw\n"
                              "data file: line.raw\n"));
  EXPECT_EQ(volume.dims, glm::ivec3(1, 5, 1));
  EXPECT_EQ(volume.at(0, 4, 0), 5);
}

TEST_F(VolumeLoaderFiles, MetaImageLocalAndMsb) {
  const dmvr::Volume expected = reference_volume(16);
  const dmvr::Volume local = dmvr::load_volume(
      write("local.mhd", mhd_header(expected, false, "LOCAL") + encode(expected, false)));
  write("msb.raw", encode(expected, true));
  const dmvr::Volume msb =
      dmvr::load_volume(write("msb.mhd", mhd_header(expected, true, "msb.raw")));
  expect_same_volume(expected, local);
  expect_same_volume(expected, msb);
  // The older key, ElementByteOrderMSB, and .mha for a single-file image.
  std::string header = mhd_header(expected, true, "LOCAL");
  header.replace(header.find("BinaryDataByteOrderMSB"), 22, "ElementByteOrderMSB");
  expect_same_volume(expected,
                     dmvr::load_volume(write("element.mha", header + encode(expected, true))));
}

TEST_F(VolumeLoaderFiles, MetaImageHeaderSizeAndElementSize) {
  const dmvr::Volume expected = reference_volume(8);
  write("h.raw", "0123456789" + encode(expected, false));
  std::string header = mhd_header(expected, false, "h.raw");
  header.insert(header.find("ElementDataFile"), "HeaderSize = 10\n");
  expect_same_volume(expected, dmvr::load_volume(write("h.mhd", header)));

  write("tail.raw", "some leading bytes" + encode(expected, false));
  header = mhd_header(expected, false, "tail.raw");
  header.insert(header.find("ElementDataFile"), "HeaderSize = -1\n");
  expect_same_volume(expected, dmvr::load_volume(write("tail.mhd", header)));

  // ElementSize stands in for ElementSpacing; an identity TransformMatrix is fine.
  header = mhd_header(expected, false, "tail.raw");
  header.replace(header.find("ElementSpacing"), 14, "ElementSize");
  header.insert(header.find("ElementDataFile"),
                "HeaderSize = -1\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 0 0 0\n");
  expect_same_volume(expected, dmvr::load_volume(write("size.mhd", header)));
}

TEST_F(VolumeLoaderFiles, VtkBinary8And16Bit) {
  for (int bits : {8, 16}) {
    const dmvr::Volume expected = reference_volume(bits);
    expect_same_volume(expected, dmvr::load_volume(write("v.vtk", vtk_file(expected))));
  }
}

TEST_F(VolumeLoaderFiles, VtkAspectRatioSignedTypesAndTrailingSections) {
  std::string file =
      "# vtk DataFile Version 2.0\nsigned\nBINARY\nDATASET STRUCTURED_POINTS\n"
      "DIMENSIONS 3 1 1\nASPECT_RATIO 2 3 4\n\nPOINT_DATA 3\nSCALARS s short\n"
      "LOOKUP_TABLE default\n" +
      encode({1, 300, 32767}, 2, true) + "\nFIELD FieldData 1\n";  // later sections are not read
  const dmvr::Volume volume = dmvr::load_volume(write("signed.vtk", file));
  EXPECT_EQ(volume.bits, 16);
  EXPECT_EQ(volume.spacing, glm::dvec3(2.0, 3.0, 4.0));
  EXPECT_EQ(volume.voxels, (std::vector<uint16_t>{1, 300, 32767}));
}

TEST_F(VolumeLoaderFiles, EveryFormatLoadsTheSameVolume) {
  for (int bits : {8, 16}) {
    const dmvr::Volume expected = reference_volume(bits);
    write("le.raw", encode(expected, false));
    write("be.raw", encode(expected, true));
    const std::vector<fs::path> files = {
        write("detached.nhdr", nrrd_header(expected, false, "le.raw")),
        write("detached_big.nhdr", nrrd_header(expected, true, "be.raw")),
        write("attached.nrrd", nrrd_header(expected, true, "") + "\n" + encode(expected, true)),
        write("detached.mhd", mhd_header(expected, false, "le.raw")),
        write("local.mhd", mhd_header(expected, true, "LOCAL") + encode(expected, true)),
        write("points.vtk", vtk_file(expected)),
    };
    for (const fs::path& file : files) {
      SCOPED_TRACE(file.filename().string() + " at " + std::to_string(bits) + " bits");
      const dmvr::Volume volume = dmvr::load_volume(file);
      expect_same_volume(expected, volume);
      EXPECT_EQ(volume.name, file.filename().string());
    }
  }
}

// --- bad input -------------------------------------------------------------------------------

// A 2x2x2 uint8 volume's header in each format, to be broken one field at a time.
const std::string kNrrd =
    "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: bad.raw\n";
const std::string kMhd =
    "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = bad.raw\n";
const std::string kVtkStart =
    "# vtk DataFile Version 3.0\nbad\nBINARY\nDATASET STRUCTURED_POINTS\n";
const std::string kVtk = kVtkStart +
                         "DIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS s unsigned_char\n"
                         "LOOKUP_TABLE default\n";
const std::string kEightBytes = "\1\2\3\4\5\6\7\10";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: no '" + from + "' in header");
  return text.replace(at, from.size(), to);
}

struct BadInput {
  std::string name;                    // the test's name
  std::string file;                    // passed to load_volume()
  std::optional<std::string> content;  // nullopt: the file does not exist
  std::string problem;                 // the message must contain this
  std::string data = kEightBytes;      // written as bad.raw unless empty
};

class VolumeLoaderBadInput : public VolumeLoaderFiles,
                             public ::testing::WithParamInterface<BadInput> {};

TEST_P(VolumeLoaderBadInput, ThrowsAnErrorNamingTheFileAndTheProblem) {
  const BadInput& bad = GetParam();
  if (!bad.data.empty()) write("bad.raw", bad.data);
  if (bad.content) write(bad.file, *bad.content);
  try {
    const dmvr::Volume volume = dmvr::load_volume(dir_ / bad.file);
    FAIL() << "no error; loaded " << volume.count() << " voxels";
  } catch (const dmvr::Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(bad.file), std::string::npos) << "no file name in: " << message;
    EXPECT_NE(message.find(bad.problem), std::string::npos)
        << "no '" << bad.problem << "' in: " << message;
  }
}

std::vector<BadInput> bad_inputs() {
  return {
      // Files and sizes.
      {"MissingHeader", "absent.nhdr", std::nullopt, "not found"},
      {"MissingDataFile", "a.nhdr", replaced(kNrrd, "bad.raw", "absent.raw"),
       "absent.raw' not found"},
      {"TruncatedData", "a.nhdr", kNrrd, "truncated", "\1\2\3\4\5\6\7"},
      {"TooMuchData", "a.nhdr", kNrrd, "header sizes disagree with the data", kEightBytes + "!"},
      {"ByteSkipPastTheData", "a.nhdr", kNrrd + "byte skip: 3\n", "truncated"},
      {"SizesOverflow", "a.nhdr", replaced(kNrrd, "2 2 2", "2000000000 2000000000 2000000000"),
       "too large"},
      {"SizesOverTheVoxelCap", "a.nhdr", replaced(kNrrd, "2 2 2", "2048 1024 1025"), "too large"},
      {"SizeZero", "a.nhdr", replaced(kNrrd, "2 2 2", "0 2 2"), "at least 1"},
      {"SizeNegative", "a.nhdr", replaced(kNrrd, "2 2 2", "2 -2 2"), "at least 1"},
      {"SizeOutOfRange", "a.nhdr", replaced(kNrrd, "2 2 2", "99999999999 1 1"), "out of range"},
      {"SizesNotANumber", "a.nhdr", replaced(kNrrd, "2 2 2", "abc 2 2"),
       "sizes: 'abc' is not a number"},
      {"SizesTrailingJunk", "a.nhdr", replaced(kNrrd, "2 2 2", "2 2x 2"), "not a number"},
      {"SizesTooFew", "a.nhdr", replaced(kNrrd, "2 2 2", "2 2"), "expected 3"},
      {"SpacingNotANumber", "a.nhdr", kNrrd + "spacings: 1 one 1\n", "not a number"},
      {"SpacingZero", "a.nhdr", kNrrd + "spacings: 1 0 1\n", "positive"},
      {"SpacingNan", "a.nhdr", kNrrd + "spacings: 1 nan 1\n", "finite"},
      // NRRD fields.
      {"NotNrrd", "a.nhdr", "NRRX0004\n" + kNrrd.substr(9), "NRRD000"},
      {"UnknownType", "a.nhdr", replaced(kNrrd, "uint8", "float"), "'float' is not supported"},
      {"EncodingGzip", "a.nhdr", replaced(kNrrd, "raw\n", "gzip\n"),
       "encoding gzip is not supported, only raw"},
      {"MissingType", "a.nhdr", replaced(kNrrd, "type: uint8\n", ""),
       "missing required field 'type:'"},
      {"MissingSizes", "a.nhdr", replaced(kNrrd, "sizes: 2 2 2\n", ""), "'sizes:'"},
      {"MissingDimension", "a.nhdr", replaced(kNrrd, "dimension: 3\n", ""), "'dimension:'"},
      {"MissingEncoding", "a.nhdr", replaced(kNrrd, "encoding: raw\n", ""), "'encoding:'"},
      {"MissingEndianFor16Bit", "a.nhdr", replaced(kNrrd, "uint8", "uint16"), "'endian:'"},
      {"BadEndian", "a.nhdr", replaced(kNrrd, "uint8", "uint16") + "endian: middle\n",
       "little or big"},
      {"DimensionTwo", "a.nhdr",
       replaced(replaced(kNrrd, "dimension: 3", "dimension: 2"), "2 2 2", "4 2"), "dimension: 3"},
      {"RotatedSpaceDirections", "a.nhdr",
       kNrrd + "space directions: (0.7,0.7,0) (0,1,0) (0,0,1)\n", "rotated"},
      {"SpaceDirectionsNone", "a.nhdr", kNrrd + "space directions: none (0,1,0) (0,0,1)\n",
       "'none'"},
      {"SpacingsAndSpaceDirections", "a.nhdr",
       kNrrd + "spacings: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n", "only one"},
      {"NegativeByteSkip", "a.nhdr", kNrrd + "byte skip: -2\n", "non-negative"},
      {"LineSkip", "a.nhdr", kNrrd + "line skip: 1\n", "line skip"},
      {"DataFileList", "a.nhdr", replaced(kNrrd, "bad.raw", "LIST"), "LIST"},
      {"FieldTwice", "a.nhdr", kNrrd + "sizes: 2 2 2\n", "twice"},
      {"NotAFieldLine", "a.nhdr", kNrrd + "just words\n", "not a 'field: value' line"},
      {"DetachedHeaderWithoutDataFile", "a.nhdr", replaced(kNrrd, "data file: bad.raw\n", ""),
       "'data file:'"},
      {"AttachedWithoutData", "a.nrrd", replaced(kNrrd, "data file: bad.raw\n", ""),
       "missing data"},
      {"AttachedTruncated", "a.nrrd", replaced(kNrrd, "data file: bad.raw\n", "") + "\n\1\2\3",
       "truncated"},
      {"NegativeInt8", "a.nhdr", replaced(kNrrd, "uint8", "int8"),
       "voxel (1,1,0) is -3; dmvr needs non-negative stored values", "\0\1\2\375\4\5\6\7"s},
      {"NegativeInt16", "a.nhdr",
       replaced(replaced(kNrrd, "uint8", "short"), "2 2 2", "2 1 2") + "endian: big\n",
       "voxel (0,0,1) is -12", encode({1, 2, -12, 3}, 2, true)},
      // MetaImage.
      {"MhdMissingDimSize", "a.mhd", replaced(kMhd, "DimSize = 2 2 2\n", ""), "'DimSize'"},
      {"MhdDimSizeNotANumber", "a.mhd", replaced(kMhd, "2 2 2", "2 two 2"), "not a number"},
      {"MhdUnknownType", "a.mhd", replaced(kMhd, "MET_UCHAR", "MET_FLOAT"),
       "'MET_FLOAT' is not supported"},
      {"MhdTwoDims", "a.mhd", replaced(replaced(kMhd, "NDims = 3", "NDims = 2"), "2 2 2", "4 2"),
       "NDims = 3"},
      {"MhdCompressed", "a.mhd", "CompressedData = True\n" + kMhd, "CompressedData"},
      {"MhdAsciiData", "a.mhd", "BinaryData = False\n" + kMhd, "BinaryData"},
      {"MhdMissingDataFileKey", "a.mhd", replaced(kMhd, "ElementDataFile = bad.raw\n", ""),
       "'ElementDataFile'"},
      {"MhdMissingDataFile", "a.mhd", replaced(kMhd, "bad.raw", "absent.raw"), "not found"},
      {"MhdTruncated", "a.mhd", kMhd, "truncated", "\1\2"},
      {"MhdTooMuchData", "a.mhd", kMhd, "disagree", kEightBytes + kEightBytes},
      {"MhdLocalTruncated", "a.mhd", replaced(kMhd, "bad.raw", "LOCAL") + "\1\2\3", "truncated"},
      {"MhdBadBool", "a.mhd", "BinaryDataByteOrderMSB = Maybe\n" + kMhd, "True or False"},
      {"MhdMsbKeysDisagree", "a.mhd",
       "BinaryDataByteOrderMSB = True\nElementByteOrderMSB = False\n" + kMhd, "disagree"},
      {"MhdNotKeyValue", "a.mhd", "this is not a header\n" + kMhd, "'Key = Value'"},
      {"MhdRotated", "a.mhd", "TransformMatrix = 0 1 0 1 0 0 0 0 1\n" + kMhd, "rotated"},
      {"MhdBadHeaderSize", "a.mhd", "HeaderSize = -5\n" + kMhd, "non-negative"},
      {"MhdChannels", "a.mhd", "ElementNumberOfChannels = 3\n" + kMhd, "ElementNumberOfChannels"},
      // VTK legacy.
      {"VtkAscii", "a.vtk", replaced(kVtk, "BINARY", "ASCII") + "1 2 3 4 5 6 7 8\n", "ASCII"},
      {"VtkNotVtk", "a.vtk", "# not vtk\n" + kVtk.substr(kVtk.find('\n') + 1), "VTK legacy"},
      {"VtkPolyData", "a.vtk", replaced(kVtk, "STRUCTURED_POINTS", "POLYDATA"),
       "STRUCTURED_POINTS"},
      {"VtkPointCountDisagrees", "a.vtk",
       replaced(kVtk, "POINT_DATA 8", "POINT_DATA 9") + kEightBytes,
       "header sizes disagree with the data"},
      {"VtkUnknownType", "a.vtk", replaced(kVtk, "unsigned_char", "float") + kEightBytes,
       "'float' is not supported"},
      {"VtkTruncated", "a.vtk", kVtk + "\1\2\3", "truncated"},
      {"VtkMissingLookupTable", "a.vtk", replaced(kVtk, "LOOKUP_TABLE default\n", "") + kEightBytes,
       "LOOKUP_TABLE"},
      {"VtkMissingDimensions", "a.vtk", replaced(kVtk, "DIMENSIONS 2 2 2\n", "") + kEightBytes,
       "DIMENSIONS"},
      {"VtkZeroDimension", "a.vtk", replaced(kVtk, "DIMENSIONS 2 2 2", "DIMENSIONS 2 0 2"),
       "at least 1"},
      {"VtkThreeComponents", "a.vtk", replaced(kVtk, "unsigned_char", "unsigned_char 3"),
       "components"},
      {"VtkNegativeChar", "a.vtk", replaced(kVtk, "unsigned_char", "char") + "\1\2\3\4\5\6\7\377",
       "voxel (1,1,1) is -1"},
      {"VtkCellData", "a.vtk", kVtkStart + "DIMENSIONS 2 2 2\nCELL_DATA 1\n", "CELL_DATA"},
      // File names.
      {"UnknownExtension", "volume.xyz", kNrrd, "unknown volume file extension '.xyz'"},
      {"NoExtension", "volume", kNrrd, "extension (none)"},
  };
}

INSTANTIATE_TEST_SUITE_P(All, VolumeLoaderBadInput, ::testing::ValuesIn(bad_inputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

TEST(VolumeLoaderVoxelCount, ChecksEachSizeAndTheProduct) {
  EXPECT_EQ(dmvr::checked_voxel_count({66, 66, 66}, "x"), 287496u);
  EXPECT_EQ(dmvr::checked_voxel_count({2048, 1024, 1024}, "x"), dmvr::kMaxVolumeVoxels);
  EXPECT_THROW(dmvr::checked_voxel_count({2048, 1024, 1025}, "x"), dmvr::Error);
  EXPECT_THROW(dmvr::checked_voxel_count({INT32_MAX, INT32_MAX, INT32_MAX}, "x"), dmvr::Error);
  EXPECT_THROW(dmvr::checked_voxel_count({1, 0, 1}, "x"), dmvr::Error);
  EXPECT_EQ(dmvr::dims_text({64, 64, 93}), "64x64x93");
}

}  // namespace
