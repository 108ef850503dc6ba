#include "smf/io/npy.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace io_npy_test {

namespace {

std::string temp_path(const std::string& name) {
  static const smf::test::TempDir dir("npy", true);  // removed when the tests end
  return (dir.path / name).string();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// A v1 .npy file as NumPy writes it: magic, version, little-endian length, dict padded to 64.
std::string npy_bytes(int major, const std::string& dict, const std::string& payload) {
  std::string header = dict;
  const size_t prefix = major == 1 ? 10 : 12;
  header.append((prefix + header.size() + 1 + 63) / 64 * 64 - prefix - header.size() - 1, ' ');
  header += '\n';
  std::string s = "\x93NUMPY";
  s += char(major);
  s += char(0);
  const uint32_t n = uint32_t(header.size());
  s += char(n & 0xff);
  s += char(n >> 8 & 0xff);
  if (major != 1) {
    s += char(n >> 16 & 0xff);
    s += char(n >> 24);
  }
  return s + header + payload;
}

std::string error_of(const std::string& path) {
  try {
    smf::read_npy(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("npy round-trips float32, float64 and int32 with shape") {
  const std::vector<float> f = {1.5f, -2.f, 3.25f, 4.f, 5.f, 6.f};
  const std::string pf = temp_path("f4.npy");
  smf::write_npy(pf, f.data(), {1, 2, 3});
  smf::NpyArray a = smf::read_npy(pf);
  CHECK(a.dtype == smf::NpyDtype::Float32);
  CHECK(a.shape == std::vector<int64_t>{1, 2, 3});
  CHECK(std::vector<float>(a.data<float>(), a.data<float>() + 6) == f);
  CHECK_THROWS_AS(a.data<double>(), std::runtime_error);
  CHECK(a.values<double>()[2] == doctest::Approx(3.25));

  const std::vector<double> d = {0.1, 1e300, -7.0};
  const std::string pd = temp_path("f8.npy");
  smf::write_npy(pd, d.data(), {3});
  a = smf::read_npy(pd);
  CHECK(a.dtype == smf::NpyDtype::Float64);
  CHECK(a.shape == std::vector<int64_t>{3});
  CHECK(std::vector<double>(a.data<double>(), a.data<double>() + 3) == d);

  const std::vector<int32_t> i = {-1, 2147483647, 0, 42};
  const std::string pi = temp_path("i4.npy");
  smf::write_npy(pi, i.data(), {2, 2});
  a = smf::read_npy(pi);
  CHECK(a.dtype == smf::NpyDtype::Int32);
  CHECK(std::vector<int32_t>(a.data<int32_t>(), a.data<int32_t>() + 4) == i);

  // Data starts on a 64-byte boundary and no temporary is left behind.
  CHECK((std::filesystem::file_size(pi) - 16) % 64 == 0);
  CHECK_FALSE(smf::test::has_temporary(pi));

  // Empty arrays and scalars.
  smf::write_npy<float>(pf, nullptr, {0, 3});
  a = smf::read_npy(pf);
  CHECK(a.shape == std::vector<int64_t>{0, 3});
  CHECK(a.size() == 0);
  const double s = 2.5;
  smf::write_npy(pd, &s, {});
  a = smf::read_npy(pd);
  CHECK(a.rank() == 0);
  CHECK(a.values<double>() == std::vector<double>{2.5});
  for (const auto& p : {pf, pd, pi}) std::remove(p.c_str());
}

TEST_CASE("npy Eigen conveniences keep row-major order") {
  Eigen::MatrixXd M(2, 3);
  M << 1, 2, 3, 4, 5, 6;
  const std::string p = temp_path("eigen.npy");
  smf::write_npy(p, M);
  const smf::NpyArray a = smf::read_npy(p);
  CHECK(a.values<double>() == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(smf::npy_to_matrix(a) == M);
  CHECK(smf::npy_to_matrix(a, 3).row(2) == Eigen::RowVector2d(5, 6));
  CHECK_THROWS_AS(smf::npy_to_matrix(a, 4), std::invalid_argument);
  std::remove(p.c_str());
}

TEST_CASE("npy reads v2 headers and big-endian data written by other tools") {
  const std::string p = temp_path("v2be.npy");
  const std::string be = std::string("\x00\x00\x00\x01\xff\xff\xff\xfe", 8);  // 1, -2 as >i4
  write_bytes(p, npy_bytes(2, "{'descr': '>i4', 'fortran_order': False, 'shape': (2,), }", be));
  const smf::NpyArray a = smf::read_npy(p);
  CHECK(a.dtype == smf::NpyDtype::Int32);
  CHECK(a.values<int>() == std::vector<int>{1, -2});
  std::remove(p.c_str());
}

TEST_CASE("damaged npy files give clear errors") {
  const std::string p = temp_path("bad.npy");
  const std::string eight(8, '\0');
  write_bytes(p, "not an npy file at all");
  CHECK(error_of(p).find("bad magic") != std::string::npos);
  CHECK(error_of(p).find(p) != std::string::npos);

  write_bytes(p, npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", eight));
  CHECK(error_of(p).find("truncated") != std::string::npos);

  write_bytes(p, npy_bytes(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (1,), }", eight));
  CHECK(error_of(p).find("Fortran") != std::string::npos);

  write_bytes(p, npy_bytes(1, "{'descr': '<i8', 'fortran_order': False, 'shape': (1,), }", eight));
  CHECK(error_of(p).find("unsupported npy dtype '<i8'") != std::string::npos);

  write_bytes(p, npy_bytes(1, "{'descr': '<f4', 'fortran_order': False, }", eight));
  CHECK(error_of(p).find("'shape'") != std::string::npos);

  // A huge shape is refused before anything is allocated.
  write_bytes(p, npy_bytes(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000, 1000000, 1000000), }", eight));
  CHECK(error_of(p).find("truncated") != std::string::npos);

  // Header length beyond the file.
  write_bytes(p, std::string("\x93NUMPY\x01\x00\xff\x7f{'descr'", 18));
  CHECK(error_of(p).find("header length") != std::string::npos);

  write_bytes(p, std::string("\x93NUMPY\x07\x00", 8));
  CHECK(error_of(p).find("version 7") != std::string::npos);

  CHECK(error_of(temp_path("missing.npy")).find("cannot open") != std::string::npos);
  std::remove(p.c_str());
}

TEST_CASE("npy rows: a window of rows, and the whole reader's header checks") {
  const std::string p = temp_path("rows.npy");
  std::vector<float> v(4 * 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i);
  smf::write_npy(p, v.data(), {4, 3});
  std::vector<int64_t> shape;
  CHECK(smf::read_npy_rows_f32(p, 1, 2, &shape) == std::vector<float>{3, 4, 5, 6, 7, 8});
  CHECK(shape == std::vector<int64_t>{4, 3});
  CHECK(smf::read_npy_rows_f32(p, 4, 0, &shape).empty());
  CHECK_THROWS_WITH_AS(smf::read_npy_rows_f32(p, 3, 2, &shape), doctest::Contains("2 rows from row 3 are outside [0, 4)"), std::out_of_range);
  CHECK_THROWS_AS(smf::read_npy_rows_f32(p, 1, std::numeric_limits<int64_t>::max(), &shape), std::out_of_range);
  // Shapes whose product wraps around int64 (2^40 * 2^40 * 16 = 2^84, 0 modulo 2^64) or needs
  // terabytes: refused from the header, nothing allocated.
  const std::string eight(8, '\0');
  for (const char* tuple : {"(1099511627776, 1099511627776, 16)", "(3, 1099511627776)", "(16, 1099511627776, 1099511627776)"}) {
    CAPTURE(tuple);
    write_bytes(p, npy_bytes(1, std::string("{'descr': '<f4', 'fortran_order': False, 'shape': ") + tuple + ", }", eight));
    CHECK_THROWS_WITH_AS(smf::read_npy_rows_f32(p, 0, 1, &shape), doctest::Contains("truncated"), std::runtime_error);
  }
  write_bytes(p, npy_bytes(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", eight));
  CHECK_THROWS_WITH_AS(smf::read_npy_rows_f32(p, 0, 1, &shape), doctest::Contains("expected float32"), std::runtime_error);
  // big-endian rows are read too
  write_bytes(p, npy_bytes(1, "{'descr': '>f4', 'fortran_order': False, 'shape': (2, 1), }", std::string("\x3f\x80\x00\x00\x40\x00\x00\x00", 8)));
  CHECK(smf::read_npy_rows_f32(p, 1, 1, &shape) == std::vector<float>{2.0f});
  std::remove(p.c_str());
}

}  // namespace io_npy_test
