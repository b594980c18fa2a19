#include "artisan/sensor/range_image_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "artisan/core/error.h"

namespace artisan {
namespace {

namespace fs = std::filesystem;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

fs::path data_dir() {
    const char* d = std::getenv("ARTISAN_TEST_DATA");
    return fs::path(d ? d : "tests/data") / "scans";
}

fs::path scratch_dir() {
    return fs::temp_directory_path() /
           ("artisan_sensor_io_" + std::to_string(getpid()));
}

/// Removes the scratch directory after the last test.
class ScratchCleanup : public ::testing::Environment {
public:
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(scratch_dir(), ec);
    }
};
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

/// A fresh scratch file path, unique per test and process.
fs::path scratch(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = scratch_dir();
    fs::create_directories(dir);
    return dir / (std::string(info->name()) + "_" + name);
}

void write_bytes(const fs::path& p, const std::string& bytes) {
    std::ofstream os(p, std::ios::binary);
    os.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string read_bytes(const fs::path& p) {
    std::ifstream is(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(is),
            std::istreambuf_iterator<char>()};
}

template <class T>
void put(std::string& s, T v, bool big_endian = false) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    if (big_endian) std::reverse(b, b + sizeof v);
    s.append(b, sizeof v);
}

/// Runs f, expects a FormatError whose message contains every one of `parts`.
template <class F>
void expect_format_error(F f, std::initializer_list<std::string> parts) {
    try {
        f();
        ADD_FAILURE() << "no FormatError";
    } catch (const FormatError& e) {
        for (const auto& part : parts)
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
                << "'" << e.what() << "' lacks '" << part << "'";
    }
}

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

/// A 7x5 cloud of float-representable values, a few NaN rows, intensity
/// and a non-trivial pose.
OrganizedCloud sample_cloud(bool with_intensity) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<float> d(-2.0f, 2.0f);
    OrganizedCloud c;
    c.width = 7;
    c.height = 5;
    c.points.resize(35, 3);
    for (Eigen::Index i = 0; i < 35; ++i)
        for (int a = 0; a < 3; ++a)
            c.points(i, a) = i % 6 == 2 ? double(kNaN) : double(d(rng));
    if (with_intensity)
        for (int i = 0; i < 35; ++i) c.intensity.push_back(d(rng) + 2.0f);
    c.sensor_to_world =
        Eigen::Translation3d(0.25, -1.5, 3.0) *
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
    return c;
}

void expect_same_cloud(const OrganizedCloud& a, const OrganizedCloud& b) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ASSERT_EQ(a.points.rows(), b.points.rows());
    for (Eigen::Index i = 0; i < a.points.rows(); ++i)
        for (int k = 0; k < 3; ++k)
            ASSERT_EQ(bits(float(a.points(i, k))), bits(float(b.points(i, k))))
                << "point " << i << " coordinate " << k;
    ASSERT_EQ(a.intensity.size(), b.intensity.size());
    for (std::size_t i = 0; i < a.intensity.size(); ++i)
        ASSERT_EQ(bits(a.intensity[i]), bits(b.intensity[i]));
    EXPECT_TRUE(
        a.sensor_to_world.matrix().isApprox(b.sensor_to_world.matrix(), 1e-12));
}

// ---------------------------------------------------------------- PCD

TEST(Pcd, RoundTripAllEncodings) {
    for (bool with_i : {true, false})
        for (auto enc : {PcdEncoding::ascii, PcdEncoding::binary,
                         PcdEncoding::binary_compressed}) {
            SCOPED_TRACE(int(enc));
            const OrganizedCloud c = sample_cloud(with_i);
            const fs::path p = scratch("cloud.pcd");
            write_pcd(p, c, enc);
            const OrganizedCloud back = read_pcd(p);
            expect_same_cloud(c, back);
            EXPECT_EQ(back.valid_count(), c.valid_count());
            EXPECT_EQ(back.valid_count(), 35 - 6);
        }
}

TEST(Pcd, WriterHeaderMatchesPcl) {
    const fs::path p = scratch("h.pcd");
    OrganizedCloud c = sample_cloud(true);
    c.sensor_to_world = Eigen::Isometry3d::Identity();
    write_pcd(p, c, PcdEncoding::binary_compressed);
    const std::string s = read_bytes(p);
    const std::string header =
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
        "WIDTH 7\nHEIGHT 5\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 35\n"
        "DATA binary_compressed\n";
    ASSERT_EQ(s.substr(0, header.size()), header);
    std::uint32_t sizes[2];
    std::memcpy(sizes, s.data() + header.size(), 8);
    EXPECT_EQ(sizes[1], 35u * 16u);                     // uncompressed
    EXPECT_EQ(s.size(), header.size() + 8 + sizes[0]);  // compressed
}

TEST(Pcd, EmptyCloud) {
    OrganizedCloud c;
    c.width = 0;
    c.height = 1;
    for (auto enc : {PcdEncoding::ascii, PcdEncoding::binary,
                     PcdEncoding::binary_compressed}) {
        const fs::path p = scratch("empty.pcd");
        write_pcd(p, c, enc);
        const auto back = read_pcd(p);
        EXPECT_EQ(back.points.rows(), 0);
        EXPECT_EQ(back.width, 0);
    }
}

TEST(Pcd, HandMadeAscii) {
    const auto c = read_pcd(data_dir() / "ascii_xyzi_3x2.pcd");
    ASSERT_EQ(c.width, 3);
    ASSERT_EQ(c.height, 2);
    EXPECT_EQ(c.valid_count(), 5);
    EXPECT_FALSE(c.valid(1, 1));
    EXPECT_TRUE(c.valid(2, 1));
    EXPECT_EQ(c.points(0, 0), double(-0.1f));
    EXPECT_EQ(c.points(0, 1), double(0.2f));
    EXPECT_EQ(c.points(0, 2), double(1.5f));
    EXPECT_EQ(c.points(5, 0), double(0.1f));
    EXPECT_EQ(c.points(5, 1), double(0.4f));
    EXPECT_EQ(c.points(5, 2), double(1.6f));
    EXPECT_EQ(c.intensity, (std::vector<float>{10, 20, 30, 40, 0, 60}));
    // VIEWPOINT 0.5 0 -1, quaternion (w 0, z 1): 180 degrees about z.
    EXPECT_TRUE(
        c.sensor_to_world.translation().isApprox(Eigen::Vector3d(0.5, 0, -1)));
    EXPECT_TRUE(c.sensor_to_world.linear().isApprox(
        Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
}

/// A binary PCD built byte by byte: x y z as F 8, a skipped I 2 field with
/// COUNT 2 between them, rgb as U 4.
TEST(Pcd, HandMadeBinaryDoublesAndRgb) {
    std::string s =
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y extra z rgb\n"
        "SIZE 8 8 2 8 4\nTYPE F F I F U\nCOUNT 1 1 2 1 1\nWIDTH 2\nHEIGHT 2\n"
        "POINTS 4\nDATA binary\n";
    const double xs[4] = {0.1, -0.2, std::nan(""), 0.3};
    for (int i = 0; i < 4; ++i) {
        put(s, xs[i]);
        put(s, 0.5 * i);
        put(s, std::int16_t(-7));
        put(s, std::int16_t(9));
        put(s, 1.25 + i);
        put(s, std::uint32_t(i == 1 ? 0xff0000u : 0x00ffffffu));
    }
    const fs::path p = scratch("b.pcd");
    write_bytes(p, s);
    const auto c = read_pcd(p);
    ASSERT_EQ(c.points.rows(), 4);
    EXPECT_EQ(c.width, 2);
    EXPECT_EQ(c.points(0, 0), 0.1);  // doubles are kept as doubles
    EXPECT_EQ(c.points(1, 0), -0.2);
    EXPECT_EQ(c.points(3, 1), 1.5);
    EXPECT_EQ(c.points(3, 2), 4.25);
    EXPECT_FALSE(c.valid(0, 1));
    EXPECT_EQ(c.valid_count(), 3);
    ASSERT_EQ(c.intensity.size(), 4u);
    EXPECT_NEAR(c.intensity[0], 255.0, 1e-3);        // white
    EXPECT_NEAR(c.intensity[1], 0.299 * 255, 1e-3);  // pure red
    EXPECT_TRUE(c.sensor_to_world.matrix().isIdentity());
}

TEST(Pcd, WrittenByPclBinaryCompressed) {
    const auto c = read_pcd(data_dir() / "pcl_xyzi_4x3_binary_compressed.pcd");
    ASSERT_EQ(c.width, 4);
    ASSERT_EQ(c.height, 3);
    EXPECT_EQ(c.valid_count(), 10);
    for (int v = 0; v < 3; ++v)
        for (int u = 0; u < 4; ++u) {
            const Eigen::Index i = v * 4 + u;
            EXPECT_EQ(c.intensity[std::size_t(i)], float(100 + u + 10 * v));
            if ((u == 1 && v == 1) || (u == 3 && v == 2)) {
                EXPECT_FALSE(c.valid(u, v));
                continue;
            }
            EXPECT_FLOAT_EQ(float(c.points(i, 0)), 0.1f * float(u) - 0.15f);
            EXPECT_FLOAT_EQ(float(c.points(i, 1)), 0.2f * float(v) - 0.2f);
            EXPECT_FLOAT_EQ(float(c.points(i, 2)),
                            1.5f + 0.01f * float(u + 4 * v));
        }
    // PCL prints the VIEWPOINT with 6 significant digits.
    EXPECT_TRUE(
        c.sensor_to_world.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((c.sensor_to_world.linear() - r).norm(), 1e-5);
}

TEST(Pcd, WrittenByPclBinaryRgb) {
    const auto c = read_pcd(data_dir() / "pcl_xyzrgb_3x2_binary.pcd");
    ASSERT_EQ(c.width, 3);
    ASSERT_EQ(c.height, 2);
    for (int v = 0; v < 2; ++v)
        for (int u = 0; u < 3; ++u) {
            const Eigen::Index i = v * 3 + u;
            EXPECT_EQ(c.points.row(i), Eigen::RowVector3d(u, v, 2));
            EXPECT_NEAR(c.intensity[std::size_t(i)],
                        0.299 * 50 * u + 0.587 * 100 * v + 0.114 * 30, 1e-3);
        }
}

TEST(Pcd, BrokenFilesNameFileAndField) {
    const std::string head = "VERSION 0.7\nFIELDS x y z\n";
    const std::string tail = "WIDTH 2\nHEIGHT 1\nPOINTS 2\n";
    const fs::path p = scratch("bad.pcd");
    const std::string name = p.string();
    auto check = [&](const std::string& bytes,
                     std::initializer_list<std::string> parts) {
        write_bytes(p, bytes);
        expect_format_error([&] { read_pcd(p); }, parts);
    };
    check(head + "SIZE 4 4\nTYPE F F F\n" + tail + "DATA ascii\n1 2 3\n4 5 6\n",
          {name, "FIELDS has 3 names but SIZE has 2 values"});
    check(head + "SIZE 4 4 4\nTYPE F F\n" + tail + "DATA ascii\n",
          {name, "TYPE has 2"});
    check("VERSION 0.7\nFIELDS x y w\nSIZE 4 4 4\nTYPE F F F\n" + tail +
              "DATA ascii\n1 2 3\n4 5 6\n",
          {name, "field 'z' missing"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "DATA ascii\n1 2 3\n",
          {name, "DATA ascii", "truncated"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "DATA ascii\n1 2\n4 5 6\n",
          {name, "point 0 has 2 values, expected 3"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "DATA ascii\n1 x 3\n",
          {name, "field 'y'", "'x'"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "DATA binary\n" +
              std::string(20, '\0'),
          {name, "DATA binary", "20 bytes", "24"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "DATA zip\n",
          {name, "DATA 'zip'"});
    check(head +
              "SIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 3\n"
              "DATA ascii\n",
          {name, "POINTS is 3 but WIDTH x HEIGHT is 2"});
    check(head + "SIZE 4 4 3\nTYPE F F F\n" + tail + "DATA ascii\n",
          {name, "SIZE of field 'z'"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail, {name, "no DATA line"});
    check("hello world\n", {name, "unknown header line 'hello'"});
    check(head +
              "SIZE 4 4 4\nTYPE F F F\nWIDTH 2000000000\nHEIGHT 1\n"
              "DATA binary\n" +
              std::string(12, '\0'),
          {name, "POINTS 2000000000 cannot fit", "DATA binary"});
    check(head + "SIZE 4 4 4\nTYPE F F F\nWIDTH -2\nDATA ascii\n",
          {name, "WIDTH is -2"});
    check(head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "VIEWPOINT 0 0 0 1 0\n" +
              "DATA ascii\n",
          {name, "VIEWPOINT has 5 values"});

    // binary_compressed: sizes that do not fit the file or the points.
    std::string bc =
        head + "SIZE 4 4 4\nTYPE F F F\n" + tail + "DATA binary_compressed\n";
    std::string big = bc;
    put(big, std::uint32_t(123));
    put(big, std::uint32_t(24));
    big += std::string(10, 'x');
    check(big, {name,
                "DATA binary_compressed: compressed size 123 exceeds "
                "the file"});
    std::string wrong = bc;
    put(wrong, std::uint32_t(4));
    put(wrong, std::uint32_t(100));
    wrong += "abcd";
    check(wrong, {name, "uncompressed size 100", "need 24"});
    std::string corrupt = bc;
    put(corrupt, std::uint32_t(4));
    put(corrupt, std::uint32_t(24));
    corrupt += "\xff\xff\xff\xff";
    check(corrupt, {name, "LZF data is corrupt"});
    check(bc + "abc", {name, "8-byte size header is missing"});

    expect_format_error([] { read_pcd("/nonexistent/dir/x.pcd"); },
                        {"/nonexistent/dir/x.pcd", "cannot open"});
}

TEST(Pcd, WriterRejectsInconsistentCloud) {
    OrganizedCloud c = sample_cloud(true);
    c.width = 6;
    EXPECT_THROW(write_pcd(scratch("x.pcd"), c, PcdEncoding::binary),
                 InputError);
}

// ---------------------------------------------------------------- PLY

PlyScene sample_scene() {
    PlyScene s;
    s.points.resize(5, 3);
    s.points << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1.0 / 3;
    s.faces.resize(3, 3);
    s.faces << 0, 1, 2, 0, 2, 3, 2, 3, 4;
    s.intensity = {1.5f, 2, 3, 4, 5};
    return s;
}

TEST(Ply, BinaryRoundTrip) {
    const fs::path p = scratch("s.ply");
    PlyScene s = sample_scene();
    write_ply_scene(p, s);
    PlyScene back = read_ply_scene(p);
    EXPECT_EQ(back.points, s.points);  // doubles, bitwise
    EXPECT_EQ(back.faces, s.faces);
    EXPECT_EQ(back.intensity, s.intensity);

    s.faces.resize(0, 3);
    s.intensity.clear();
    write_ply_scene(p, s);
    back = read_ply_scene(p);
    EXPECT_EQ(back.points, s.points);
    EXPECT_EQ(back.faces.rows(), 0);
    EXPECT_TRUE(back.intensity.empty());
}

TEST(Ply, AsciiWithQuadAndExtraElement) {
    const fs::path p = scratch("a.ply");
    write_bytes(p,
                "ply\r\nformat ascii 1.0\ncomment hand-made\n"
                "element vertex 4\nproperty float x\nproperty float y\n"
                "property float z\nproperty uchar red\n"
                "property float intensity\n"
                "element face 2\nproperty list uchar int vertex_indices\n"
                "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                "end_header\n"
                "0 0 0 255 10\n1 0 0 0 20\n1 1 0 0 30\n0 1 0.5 0 40\n"
                "4 0 1 2 3\n3 3 2 1\n0 1\n");
    const PlyScene s = read_ply_scene(p);
    ASSERT_EQ(s.points.rows(), 4);
    EXPECT_EQ(s.points.row(3), Eigen::RowVector3d(0, 1, 0.5));
    EXPECT_EQ(s.intensity, (std::vector<float>{10, 20, 30, 40}));
    ASSERT_EQ(s.faces.rows(), 3);  // the quad becomes a fan of two
    EXPECT_EQ(s.faces.row(0), Eigen::RowVector3i(0, 1, 2));
    EXPECT_EQ(s.faces.row(1), Eigen::RowVector3i(0, 2, 3));
    EXPECT_EQ(s.faces.row(2), Eigen::RowVector3i(3, 2, 1));
}

TEST(Ply, BinaryBigEndianHandMade) {
    std::string b =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
        "property double x\nproperty double y\nproperty double z\n"
        "element face 1\nproperty list int int vertex_index\nend_header\n";
    const double v[9] = {0.1, 0.2, 0.3, 1, 2, 3, -4, -5, -6};
    for (double d : v) put(b, d, true);
    put(b, std::int32_t(3), true);
    for (std::int32_t i : {2, 1, 0}) put(b, i, true);
    const fs::path p = scratch("be.ply");
    write_bytes(p, b);
    const PlyScene s = read_ply_scene(p);
    ASSERT_EQ(s.points.rows(), 3);
    EXPECT_EQ(s.points.row(0), Eigen::RowVector3d(0.1, 0.2, 0.3));
    EXPECT_EQ(s.points.row(2), Eigen::RowVector3d(-4, -5, -6));
    ASSERT_EQ(s.faces.rows(), 1);
    EXPECT_EQ(s.faces.row(0), Eigen::RowVector3i(2, 1, 0));
    EXPECT_TRUE(s.intensity.empty());
}

TEST(Ply, BrokenFilesNameFileAndField) {
    const fs::path p = scratch("bad.ply");
    const std::string name = p.string();
    auto check = [&](const std::string& bytes,
                     std::initializer_list<std::string> parts) {
        write_bytes(p, bytes);
        expect_format_error([&] { read_ply_scene(p); }, parts);
    };
    const std::string xyz_head =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n";
    check(xyz_head + std::string(20, '\0'),
          {name, "element 'vertex' item 1 of 2", "truncated"});
    check(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
        "property float z\nend_header\n1 2\n",
        {name, "vertex property 'y' missing"});
    check("PLY\nformat ascii 1.0\n", {name, "not a PLY file"});
    check("ply\nformat binary_middle_endian 1.0\nend_header\n",
          {name, "format 'binary_middle_endian'"});
    check("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
          {name, "end_header"});
    check(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n"
        "end_header\n",
        {name, "property 'x'", "float128"});
    check(
        "ply\nformat ascii 1.0\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n",
        {name, "element 'vertex' missing"});
    check(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n"
        "0 0 0\n3 0 0 5\n",
        {name, "element 'face' item 0 of 1", "vertex index 5 out of range"});
    check(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n0 zero 0\n",
        {name, "'zero' is not a number"});
}

// ---------------------------------------------------------------- .arimg

TEST(Arimg, LaserRoundTripWithIntensity) {
    RangeImage im =
        RangeImage::empty(SensorModel::laser_scanner({.width_px = 9,
                                                      .height_px = 4,
                                                      .fov_h_deg = 31.5,
                                                      .fov_v_deg = 20.25,
                                                      .range_bits = 11,
                                                      .ambiguity_m = 7.5,
                                                      .standoff_m = 1.25}));
    for (std::size_t i = 0; i < im.range_m.size(); ++i) {
        im.range_m[i] = i % 5 == 0 ? kNaN : 1.0f + 0.1f * float(i);
        im.intensity.push_back(float(i) * 0.37f);
    }
    im.sensor_to_world =
        Eigen::Translation3d(0.1, 0.2, 0.3) *
        Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.2).normalized());
    const fs::path p = scratch("l.arimg");
    write_range_image(p, im);
    const RangeImage back = read_range_image(p);
    EXPECT_EQ(back.sensor.kind(), SensorModel::Kind::laser_scanner);
    const auto& a = back.sensor.laser_params();
    EXPECT_EQ(a.width_px, 9);
    EXPECT_EQ(a.height_px, 4);
    EXPECT_EQ(a.fov_h_deg, 31.5);
    EXPECT_EQ(a.fov_v_deg, 20.25);
    EXPECT_EQ(a.range_bits, 11);
    EXPECT_EQ(a.ambiguity_m, 7.5);
    EXPECT_EQ(a.standoff_m, 1.25);
    EXPECT_EQ(back.sensor_to_world.matrix(), im.sensor_to_world.matrix());
    ASSERT_EQ(back.range_m.size(), im.range_m.size());
    for (std::size_t i = 0; i < im.range_m.size(); ++i)
        EXPECT_EQ(bits(back.range_m[i]), bits(im.range_m[i]));
    EXPECT_EQ(back.intensity, im.intensity);
    // Exact size: two lines, then 2 rasters of 36 float32.
    const std::string s = read_bytes(p);
    EXPECT_EQ(s.rfind("ARTISAN-RANGE-IMAGE 1\n{", 0), 0u);
    const std::size_t eol2 = s.find('\n', s.find('\n') + 1);
    EXPECT_EQ(s.size() - eol2 - 1, 2u * 36u * 4u);
}

TEST(Arimg, PinholeRoundTripWithoutIntensity) {
    RangeImage im =
        RangeImage::empty(SensorModel::pinhole({.width_px = 5,
                                                .height_px = 3,
                                                .fx_px = 4.125,
                                                .fy_px = 4.5,
                                                .cx_px = 2.1,
                                                .cy_px = 0.9,
                                                .min_range_m = 0.2,
                                                .max_range_m = 4.0}));
    im.range_m[7] = 1.75f;
    const fs::path p = scratch("p.arimg");
    write_range_image(p, im);
    const RangeImage back = read_range_image(p);
    EXPECT_EQ(back.sensor.kind(), SensorModel::Kind::pinhole);
    const auto& q = back.sensor.pinhole_params();
    EXPECT_EQ(q.fx_px, 4.125);
    EXPECT_EQ(q.fy_px, 4.5);
    EXPECT_EQ(q.cx_px, 2.1);
    EXPECT_EQ(q.cy_px, 0.9);
    EXPECT_EQ(q.min_range_m, 0.2);
    EXPECT_EQ(q.max_range_m, 4.0);
    EXPECT_TRUE(back.intensity.empty());
    EXPECT_TRUE(back.sensor_to_world.matrix().isIdentity(0));
    EXPECT_EQ(back.range_m[7], 1.75f);
    EXPECT_FALSE(back.valid(0, 0));
    EXPECT_TRUE(back.valid(2, 1));
}

TEST(Arimg, BrokenFilesNameFileAndField) {
    RangeImage im = RangeImage::empty(
        SensorModel::laser_scanner({.width_px = 2, .height_px = 2}));
    const fs::path good = scratch("good.arimg");
    write_range_image(good, im);
    const std::string s = read_bytes(good);
    const std::size_t eol1 = s.find('\n'), eol2 = s.find('\n', eol1 + 1);
    const std::string json = s.substr(eol1 + 1, eol2 - eol1 - 1);
    const std::string raster = s.substr(eol2 + 1);
    const fs::path p = scratch("bad.arimg");
    const std::string name = p.string();
    auto check = [&](const std::string& bytes,
                     std::initializer_list<std::string> parts) {
        write_bytes(p, bytes);
        expect_format_error([&] { read_range_image(p); }, parts);
    };
    auto replace = [&](std::string from, std::string to) {
        std::string j = json;
        const auto at = j.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return j.replace(at, from.size(), to);
    };
    check("P5\n2 2\n", {name, "not an .arimg file"});
    check("ARTISAN-RANGE-IMAGE 2\n" + json + "\n" + raster,
          {name, "version '2'"});
    check(s.substr(0, s.size() - 3), {name, "truncated"});
    check(s + "x", {name, "trailing bytes"});
    check("ARTISAN-RANGE-IMAGE 1\n{\"kind\": \n" + raster,
          {name, "JSON header line"});
    check("ARTISAN-RANGE-IMAGE 1\n" +
              replace("\"laser_scanner\"", "\"sonar\"") + "\n" + raster,
          {name, "'kind'", "sonar"});
    check("ARTISAN-RANGE-IMAGE 1\n" + replace("\"fov_h_deg\"", "\"fov\"") +
              "\n" + raster,
          {name, "'params.fov_h_deg' missing"});
    check("ARTISAN-RANGE-IMAGE 1\n" +
              replace("\"ambiguity_m\":10.0", "\"ambiguity_m\":-1.0") + "\n" +
              raster,
          {name, "LaserScannerParams.ambiguity_m"});
    check("ARTISAN-RANGE-IMAGE 1\n" + replace("\"width\":2", "\"width\":3") +
              "\n" + raster,
          {name, "'width'"});
    check("ARTISAN-RANGE-IMAGE 1\n" +
              replace("[[1.0,0.0,0.0,0.0]", "[[2.0,0.0,0.0,0.0]") + "\n" +
              raster,
          {name, "'sensor_to_world' is not a rigid transform"});
    check("ARTISAN-RANGE-IMAGE 1\n" +
              replace("\"has_intensity\":false", "\"has_intensity\":true") +
              "\n" + raster,
          {name, "truncated"});
}

}  // namespace
}  // namespace artisan
