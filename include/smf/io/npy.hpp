#pragma once
// NumPy .npy files: float32, float64 and int32 arrays in C order, format versions 1.0, 2.0 and
// 3.0 on read (little- or big-endian), version 1.0 on write (2.0 when the header needs it).
// Spec: https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "smf/io/atomic_file.hpp"
#include "smf/io/bytes.hpp"

namespace smf {

enum class NpyDtype { Float32, Float64, Int32 };

// A loaded array; values are held in the file's dtype, converted to native byte order.
struct NpyArray {
  NpyDtype dtype = NpyDtype::Float64;
  std::vector<int64_t> shape;  // C order (last index fastest)
  std::vector<unsigned char> bytes;

  int64_t size() const {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    return n;
  }
  int rank() const { return int(shape.size()); }

  // Pointer to the values; throws unless T is the stored dtype.
  template <class T>
  const T* data() const;
  // All values converted to T (any stored dtype).
  template <class T>
  std::vector<T> values() const;
};

namespace npy_detail {

template <class T>
constexpr NpyDtype dtype_of() {
  static_assert(std::is_same<T, float>::value || std::is_same<T, double>::value ||
                    std::is_same<T, int32_t>::value,
                "npy: supported element types are float, double and int32_t");
  return std::is_same<T, float>::value ? NpyDtype::Float32
         : std::is_same<T, double>::value ? NpyDtype::Float64
                                          : NpyDtype::Int32;
}

inline int dtype_size(NpyDtype d) { return d == NpyDtype::Float64 ? 8 : 4; }
inline const char* dtype_descr(NpyDtype d) {
  return d == NpyDtype::Float32 ? "<f4" : d == NpyDtype::Float64 ? "<f8" : "<i4";
}
inline const char* dtype_name(NpyDtype d) {
  return d == NpyDtype::Float32 ? "float32" : d == NpyDtype::Float64 ? "float64" : "int32";
}

// Text of the value for `key` in the header dict, e.g. "'<f4'" or "(3, 4)" or "False".
inline std::string dict_value(const std::string& header, const std::string& key, const std::string& path) {
  const std::string quoted[2] = {"'" + key + "'", "\"" + key + "\""};
  size_t at = std::string::npos;
  for (const auto& q : quoted)
    if ((at = header.find(q)) != std::string::npos) {
      at += q.size();
      break;
    }
  if (at == std::string::npos) throw std::runtime_error(path + ": npy header has no '" + key + "' key");
  at = header.find(':', at);
  if (at == std::string::npos) throw std::runtime_error(path + ": npy header: no ':' after '" + key + "'");
  ++at;
  while (at < header.size() && header[at] == ' ') ++at;
  size_t end = at;
  if (end < header.size() && header[end] == '(') {
    end = header.find(')', end);
    if (end == std::string::npos) throw std::runtime_error(path + ": npy header: unterminated shape tuple");
    return header.substr(at, end + 1 - at);
  }
  while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  std::string v = header.substr(at, end - at);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

inline std::vector<int64_t> parse_shape(const std::string& tuple, const std::string& path) {
  std::vector<int64_t> shape;
  size_t i = 1;  // skip '('
  const size_t n = tuple.size() - 1;
  while (i < n) {
    while (i < n && (tuple[i] == ' ' || tuple[i] == ',')) ++i;
    if (i >= n) break;
    if (tuple[i] < '0' || tuple[i] > '9')
      throw std::runtime_error(path + ": npy header: bad shape " + tuple);
    int64_t v = 0;
    while (i < n && tuple[i] >= '0' && tuple[i] <= '9') {
      v = v * 10 + (tuple[i] - '0');
      if (v > (int64_t(1) << 40)) throw std::runtime_error(path + ": npy header: dimension too large in " + tuple);
      ++i;
    }
    shape.push_back(v);
    if (shape.size() > 32) throw std::runtime_error(path + ": npy header: more than 32 dimensions");
  }
  return shape;
}

}  // namespace npy_detail

template <class T>
const T* NpyArray::data() const {
  if (npy_detail::dtype_of<T>() != dtype)
    throw std::runtime_error(std::string("NpyArray::data: array holds ") + npy_detail::dtype_name(dtype) +
                             ", asked for " + npy_detail::dtype_name(npy_detail::dtype_of<T>()));
  return reinterpret_cast<const T*>(bytes.data());
}

template <class T>
std::vector<T> NpyArray::values() const {
  std::vector<T> out(static_cast<size_t>(size()));
  for (size_t i = 0; i < out.size(); ++i) {
    const unsigned char* p = bytes.data() + i * npy_detail::dtype_size(dtype);
    if (dtype == NpyDtype::Float32) {
      float v; std::memcpy(&v, p, 4); out[i] = T(v);
    } else if (dtype == NpyDtype::Float64) {
      double v; std::memcpy(&v, p, 8); out[i] = T(v);
    } else {
      int32_t v; std::memcpy(&v, p, 4); out[i] = T(v);
    }
  }
  return out;
}

namespace npy_detail {

struct Header {
  NpyDtype dtype = NpyDtype::Float32;
  bool swap = false;            // the data's byte order is not the host's
  std::vector<int64_t> shape;
  std::string tuple;            // the shape as written, for messages
  int64_t data_offset = 0;      // bytes before the data
  int64_t count = 0;            // prod(shape), checked: count * dtype size <= the data bytes present
};

// The header of the .npy file open in `in`, checked against the file's size before anything is
// allocated (no overflow: dims <= 2^40, the product checked per step). Throws naming the file.
inline Header read_header(std::ifstream& in, const std::string& path) {
  in.seekg(0, std::ios::end);
  const int64_t file_size = int64_t(in.tellg());
  in.seekg(0, std::ios::beg);

  unsigned char pre[8];
  if (!in.read(reinterpret_cast<char*>(pre), 8) || std::memcmp(pre, "\x93NUMPY", 6) != 0)
    throw std::runtime_error(path + ": not an npy file (bad magic string)");
  const int major = pre[6];
  if (major < 1 || major > 3)
    throw std::runtime_error(path + ": unsupported npy format version " + std::to_string(major) + "." +
                             std::to_string(int(pre[7])));
  uint32_t header_len = 0;
  if (major == 1) {
    unsigned char b[2];
    if (!in.read(reinterpret_cast<char*>(b), 2)) throw std::runtime_error(path + ": npy file truncated in header length");
    header_len = uint32_t(b[0]) | uint32_t(b[1]) << 8;
  } else {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) throw std::runtime_error(path + ": npy file truncated in header length");
    header_len = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  }
  const int64_t prefix = major == 1 ? 10 : 12;
  if (header_len > (1u << 20) || prefix + int64_t(header_len) > file_size)
    throw std::runtime_error(path + ": npy header length " + std::to_string(header_len) +
                             " exceeds the file or the 1 MiB cap");
  std::string header(header_len, '\0');
  if (!in.read(&header[0], header_len)) throw std::runtime_error(path + ": npy file truncated in header");

  std::string descr = dict_value(header, "descr", path);
  if (descr.size() < 3 || (descr.front() != '\'' && descr.front() != '"'))
    throw std::runtime_error(path + ": npy header: bad descr " + descr);
  descr = descr.substr(1, descr.size() - 2);
  if (descr.size() != 3) throw std::runtime_error(path + ": unsupported npy dtype '" + descr + "'");
  const char order = descr[0];
  const std::string kind = descr.substr(1);
  Header h;
  if (kind == "f4") h.dtype = NpyDtype::Float32;
  else if (kind == "f8") h.dtype = NpyDtype::Float64;
  else if (kind == "i4") h.dtype = NpyDtype::Int32;
  else throw std::runtime_error(path + ": unsupported npy dtype '" + descr + "' (float32, float64, int32 only)");
  if (order != '<' && order != '>' && order != '=' && order != '|')
    throw std::runtime_error(path + ": npy dtype '" + descr + "' has an unknown byte order");
  h.swap = (order == '>') == host_little_endian();

  const std::string fortran = dict_value(header, "fortran_order", path);
  if (fortran == "True") throw std::runtime_error(path + ": Fortran-order npy arrays are not supported (save in C order)");
  if (fortran != "False") throw std::runtime_error(path + ": npy header: bad fortran_order " + fortran);

  h.tuple = dict_value(header, "shape", path);
  if (h.tuple.empty() || h.tuple.front() != '(') throw std::runtime_error(path + ": npy header: bad shape " + h.tuple);
  h.shape = parse_shape(h.tuple, path);

  h.data_offset = prefix + int64_t(header_len);
  const int64_t avail = file_size - h.data_offset;
  h.count = 1;
  for (int64_t d : h.shape) {
    if (d != 0 && h.count > avail / d) throw std::runtime_error(path + ": npy data truncated: shape " + h.tuple + " needs more bytes than the file holds");
    h.count *= d;
  }
  const int64_t need = h.count * dtype_size(h.dtype);
  if (need > avail)
    throw std::runtime_error(path + ": npy data truncated: shape " + h.tuple + " needs " + std::to_string(need) +
                             " bytes, file has " + std::to_string(avail));
  return h;
}

// Reverses the byte order of `count` values of `width` bytes in place.
inline void swap_bytes(unsigned char* p, int64_t count, int width) {
  for (int64_t i = 0; i < count; ++i)
    for (int j = 0; j < width / 2; ++j) std::swap(p[i * width + j], p[i * width + width - 1 - j]);
}

}  // namespace npy_detail

// Read a .npy file. Throws std::runtime_error naming the file and the problem (bad magic,
// unsupported dtype, Fortran order, truncated data, header too large).
inline NpyArray read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open npy file");
  const npy_detail::Header h = npy_detail::read_header(in, path);
  NpyArray a;
  a.dtype = h.dtype, a.shape = h.shape;
  const int64_t need = h.count * npy_detail::dtype_size(a.dtype);
  a.bytes.resize(size_t(need));
  if (need > 0 && !in.read(reinterpret_cast<char*>(a.bytes.data()), need))
    throw std::runtime_error(path + ": npy data truncated while reading");
  if (h.swap) npy_detail::swap_bytes(a.bytes.data(), h.count, npy_detail::dtype_size(a.dtype));
  return a;
}

// Rows [row0, row0 + rows) along the first axis of a float32 C-order .npy file, read by seeking
// past the others. Returns the values and the file's full shape in *shape.
inline std::vector<float> read_npy_rows_f32(const std::string& path, int64_t row0, int64_t rows, std::vector<int64_t>* shape) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open npy file");
  const npy_detail::Header h = npy_detail::read_header(in, path);
  if (h.dtype != NpyDtype::Float32) throw std::runtime_error(path + ": expected float32 data, found " + npy_detail::dtype_name(h.dtype));
  if (h.shape.empty()) throw std::runtime_error(path + ": npy array has rank 0, expected rows");
  *shape = h.shape;
  const int64_t n = h.shape[0], row_size = n ? h.count / n : 0;
  if (row0 < 0 || rows < 0 || row0 > n || rows > n - row0)
    throw std::out_of_range(path + ": " + std::to_string(rows) + " rows from row " + std::to_string(row0) + " are outside [0, " +
                            std::to_string(n) + ")");
  std::vector<float> out(size_t(rows * row_size));
  in.seekg(h.data_offset + row0 * row_size * 4);
  if (!out.empty() && !in.read(reinterpret_cast<char*>(out.data()), std::streamsize(out.size() * 4)))
    throw std::runtime_error(path + ": npy data truncated while reading rows");
  if (h.swap) npy_detail::swap_bytes(reinterpret_cast<unsigned char*>(out.data()), int64_t(out.size()), 4);
  return out;
}

namespace npy_detail {
// The bytes before the data of a C-order .npy of T with this shape: magic, version 1.0 (2.0 when
// the dict needs it), length, dict padded so that the data starts on a 64-byte boundary. Throws
// on a negative dimension or on a big-endian host (the data is written as the host holds it).
template <class T>
std::string file_header(const std::vector<int64_t>& shape, const std::string& path) {
  std::string tuple = "(";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] < 0) throw std::invalid_argument(path + ": npy: negative dimension " + std::to_string(shape[i]));
    tuple += std::to_string(shape[i]) + (shape.size() == 1 ? "," : i + 1 < shape.size() ? ", " : "");
  }
  tuple += ")";
  if (!host_little_endian()) throw std::runtime_error(path + ": npy: big-endian hosts are not supported");
  std::string dict = std::string("{'descr': '") + dtype_descr(dtype_of<T>()) + "', 'fortran_order': False, 'shape': " + tuple + ", }";
  const bool v2 = dict.size() + 11 > 65535;
  const size_t prefix = v2 ? 12 : 10;
  const size_t total = (prefix + dict.size() + 1 + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  const uint32_t len = uint32_t(dict.size());
  std::string h = "\x93NUMPY";
  h += char(v2 ? 2 : 1), h += char(0);
  for (int i = 0; i < (v2 ? 4 : 2); ++i) h += char(len >> (8 * i) & 0xff);
  return h + dict;
}
}  // namespace npy_detail

// Write `data` (C order, prod(shape) values) as a .npy file, atomically.
template <class T>
void write_npy(const std::string& path, const T* data, const std::vector<int64_t>& shape) {
  const std::string header = npy_detail::file_header<T>(shape, path);
  int64_t count = 1;
  for (int64_t d : shape) count *= d;
  if (count > 0 && data == nullptr) throw std::invalid_argument(path + ": write_npy: null data");
  write_file_atomic(path, [&](std::ostream& out) {
    out.write(header.data(), std::streamsize(header.size()));
    out.write(reinterpret_cast<const char*>(data), std::streamsize(count * sizeof(T)));
  });
}

template <class Derived>
void write_npy(const std::string& path, const Eigen::DenseBase<Derived>& M) {
  using Scalar = typename Derived::Scalar;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = M;
  write_npy<Scalar>(path, R.data(), {int64_t(R.rows()), int64_t(R.cols())});
}

// A rank-1 or rank-2 array as a double matrix (rank 1 gives a column). Other ranks throw;
// reshape with `rows` (e.g. T by K*3 for a T×K×3 array) by passing rows > 0.
inline Eigen::MatrixXd npy_to_matrix(const NpyArray& a, int64_t rows = -1) {
  int64_t r, c;
  if (rows > 0) {
    if (a.size() % rows != 0)
      throw std::invalid_argument("npy_to_matrix: " + std::to_string(a.size()) + " values do not split into " +
                                  std::to_string(rows) + " rows");
    r = rows;
    c = a.size() / rows;
  } else if (a.rank() == 1) {
    r = a.shape[0];
    c = 1;
  } else if (a.rank() == 2) {
    r = a.shape[0];
    c = a.shape[1];
  } else {
    throw std::invalid_argument("npy_to_matrix: rank " + std::to_string(a.rank()) + " array; pass rows to reshape");
  }
  const std::vector<double> v = a.values<double>();
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), r, c);
}

}  // namespace smf
