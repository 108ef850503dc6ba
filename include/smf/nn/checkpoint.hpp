#pragma once
// Checkpoints: one binary file holding a model's config (JSON), its named tensors and optionally
// its optimizer's state. Written to "<path>.tmp.<pid>" and renamed over <path>, so a crash never
// leaves a half-written checkpoint. All integers little-endian.
//
//   header   magic "SMFCKPT\0" (8) | u32 version | u32 n_tensors | u32 n_optimizer_tensors |
//            u64 config_len | config JSON | u64 optimizer_len | optimizer JSON ("null": none) |
//            u32 crc32(header so far)
//   records  (model tensors, then optimizer tensors) u32 name_len | name | u8 dtype (1 f32, 2 f64) |
//            u8 rank | u64 dims[rank] | data (row-major) | u32 crc32(record so far)
//   trailer  u32 crc32(everything before it)
//
// Reading checks every length against the bytes left and every CRC, so a truncated, corrupted,
// wrong-version or mismatched file throws CheckpointError naming the byte offset or the tensor,
// and never crashes. Loading into a module checks every name and shape before changing anything.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "smf/io/atomic_file.hpp"
#include "smf/io/bytes.hpp"
#include "smf/nn/adam.hpp"
#include "smf/nn/module.hpp"

namespace smf::nn {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr uint32_t kCheckpointVersion = 1;
constexpr char kCheckpointMagic[8] = {'S', 'M', 'F', 'C', 'K', 'P', 'T', '\0'};

template <class T>
struct Checkpoint {
  using NamedTensor = std::pair<std::string, Tensor<T>>;
  nlohmann::json config;     // the model's config, to rebuild it before loading
  std::vector<NamedTensor> tensors;
  nlohmann::json optimizer;  // null when no optimizer state was saved
  std::vector<NamedTensor> optimizer_tensors;
};

namespace detail {

// Appends little-endian values to a byte buffer.
struct ByteWriter {
  std::vector<unsigned char> bytes;
  template <class U>
  void put(U v) {
    unsigned char b[sizeof(U)];
    std::memcpy(b, &v, sizeof(U));
    if (!host_little_endian()) std::reverse(b, b + sizeof(U));
    bytes.insert(bytes.end(), b, b + sizeof(U));
  }
  void put_bytes(const void* p, std::size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    bytes.insert(bytes.end(), c, c + n);
  }
  void put_string64(const std::string& s) {
    put<uint64_t>(s.size());
    put_bytes(s.data(), s.size());
  }
  void put_crc_since(std::size_t start) { put<uint32_t>(crc32(bytes.data() + start, bytes.size() - start)); }
};

// Reads little-endian values with a bounds check that names what was being read and where.
struct ByteReader {
  const std::vector<unsigned char>& bytes;
  std::string path;
  std::size_t pos = 0;
  void need(std::size_t n, const std::string& what) const {
    if (n > bytes.size() - pos)
      throw CheckpointError("checkpoint '" + path + "': truncated at byte offset " + std::to_string(pos) +
                            " reading " + what + " (needs " + std::to_string(n) + " bytes, " +
                            std::to_string(bytes.size() - pos) + " left)");
  }
  template <class U>
  U get(const std::string& what) {
    need(sizeof(U), what);
    unsigned char b[sizeof(U)];
    std::memcpy(b, bytes.data() + pos, sizeof(U));
    if (!host_little_endian()) std::reverse(b, b + sizeof(U));
    pos += sizeof(U);
    U v;
    std::memcpy(&v, b, sizeof(U));
    return v;
  }
  std::string get_string(std::size_t n, const std::string& what) {
    need(n, what);
    std::string s(reinterpret_cast<const char*>(bytes.data() + pos), n);
    pos += n;
    return s;
  }
  void check_crc_since(std::size_t start, const std::string& what) {
    const uint32_t computed = crc32(bytes.data() + start, pos - start);
    const std::size_t at = pos;
    const uint32_t stored = get<uint32_t>("the checksum of " + what);
    if (stored != computed)
      throw CheckpointError("checkpoint '" + path + "': checksum mismatch for " + what + " (bytes " +
                            std::to_string(start) + ".." + std::to_string(at) + "): the file is corrupted");
  }
};

template <class T>
void put_tensor(ByteWriter& w, const std::string& name, const Tensor<T>& t) {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "checkpoints hold float or double tensors");
  const std::size_t start = w.bytes.size();
  w.put<uint32_t>(uint32_t(name.size()));
  w.put_bytes(name.data(), name.size());
  w.put<uint8_t>(std::is_same_v<T, float> ? 1 : 2);
  w.put<uint8_t>(uint8_t(t.rank()));
  for (int i = 0; i < t.rank(); ++i) w.put<uint64_t>(uint64_t(t.size(i)));
  if (host_little_endian()) w.put_bytes(t.data(), t.bytes());
  else
    for (int64_t i = 0; i < t.numel(); ++i) w.put<T>(t[i]);
  w.put_crc_since(start);
}

template <class T, class U>
Tensor<T> get_data(ByteReader& r, const Shape& s) {
  Tensor<T> t = Tensor<T>::empty(s);
  for (int64_t i = 0; i < s.numel(); ++i) t[i] = T(r.get<U>("data"));
  return t;
}

template <class T>
std::pair<std::string, Tensor<T>> get_tensor(ByteReader& r, std::size_t index) {
  const std::size_t start = r.pos;
  const std::string where = "tensor #" + std::to_string(index);
  const uint32_t name_len = r.get<uint32_t>("the name length of " + where);
  if (name_len > 4096)
    throw CheckpointError("checkpoint '" + r.path + "': " + where + " at byte offset " + std::to_string(start) +
                          " has an implausible name length " + std::to_string(name_len) + " (corrupted?)");
  const std::string name = r.get_string(name_len, "the name of " + where);
  const std::string what = "tensor '" + name + "'";
  const uint8_t dtype = r.get<uint8_t>("the dtype of " + what);
  const uint8_t rank = r.get<uint8_t>("the rank of " + what);
  if ((dtype != 1 && dtype != 2) || rank > Shape::kMaxRank)
    throw CheckpointError("checkpoint '" + r.path + "': " + what + " at byte offset " + std::to_string(start) +
                          " has dtype " + std::to_string(dtype) + " and rank " + std::to_string(rank) +
                          " (expected dtype 1 or 2, rank <= 4: corrupted?)");
  std::vector<int64_t> dims;
  uint64_t numel = 1;
  const std::size_t elem = dtype == 1 ? 4 : 8;
  for (int i = 0; i < rank; ++i) {
    const uint64_t d = r.get<uint64_t>("the shape of " + what);
    // A dimension that cannot fit in the file is corruption, not a request to allocate.
    if (d > (r.bytes.size() / elem) || (d && numel > (r.bytes.size() / elem) / d))
      throw CheckpointError("checkpoint '" + r.path + "': " + what + " has dimension " + std::to_string(d) +
                            " at byte offset " + std::to_string(r.pos - 8) + ", larger than the file (corrupted?)");
    dims.push_back(int64_t(d));
    numel *= d;
  }
  r.need(numel * elem, "the data of " + what);
  Shape s(dims);
  Tensor<T> t = dtype == 1 ? get_data<T, float>(r, s) : get_data<T, double>(r, s);
  r.check_crc_since(start, what);
  return {name, std::move(t)};
}

inline std::vector<unsigned char> read_file_bytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw CheckpointError("checkpoint '" + path + "': cannot open for reading");
  std::vector<unsigned char> bytes;
  unsigned char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  const bool err = std::ferror(f);
  std::fclose(f);
  if (err) throw CheckpointError("checkpoint '" + path + "': read error");
  return bytes;
}

struct ParsedHeader {
  nlohmann::json config, optimizer;
  uint32_t n_tensors = 0, n_optimizer = 0;
};

inline ParsedHeader read_header(ByteReader& r) {
  ParsedHeader h;
  const std::string magic = r.get_string(8, "the magic number");
  if (std::memcmp(magic.data(), kCheckpointMagic, 8) != 0)
    throw CheckpointError("checkpoint '" + r.path + "': not an smf checkpoint (bad magic number at byte offset 0)");
  const uint32_t version = r.get<uint32_t>("the format version");
  if (version != kCheckpointVersion)
    throw CheckpointError("checkpoint '" + r.path + "': format version " + std::to_string(version) +
                          " at byte offset 8 is not supported (this build reads version " +
                          std::to_string(kCheckpointVersion) + ")");
  h.n_tensors = r.get<uint32_t>("the tensor count");
  h.n_optimizer = r.get<uint32_t>("the optimizer tensor count");
  const uint64_t n_cfg = r.get<uint64_t>("the length of the config JSON");
  const std::size_t cfg_at = r.pos;
  const std::string cfg = r.get_string(std::size_t(n_cfg), "the config JSON");
  const uint64_t n_opt = r.get<uint64_t>("the length of the optimizer JSON");
  const std::size_t opt_at = r.pos;
  const std::string opt = r.get_string(std::size_t(n_opt), "the optimizer JSON");
  r.check_crc_since(0, "the header");
  // Parsed only once the checksum passed, so corruption is reported as corruption.
  auto parse = [&](const std::string& text, std::size_t at, const char* what) {
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw CheckpointError("checkpoint '" + r.path + "': the " + what + " at byte offset " + std::to_string(at) +
                            " is not valid JSON: " + e.what());
    }
  };
  h.config = parse(cfg, cfg_at, "config JSON");
  h.optimizer = parse(opt, opt_at, "optimizer JSON");
  return h;
}

}  // namespace detail

template <class T>
void write_checkpoint(const std::string& path, const Checkpoint<T>& c) {
  detail::ByteWriter w;
  w.put_bytes(kCheckpointMagic, 8);
  w.put<uint32_t>(kCheckpointVersion);
  w.put<uint32_t>(uint32_t(c.tensors.size()));
  w.put<uint32_t>(uint32_t(c.optimizer_tensors.size()));
  w.put_string64(c.config.dump());
  w.put_string64(c.optimizer.dump());
  w.put_crc_since(0);
  for (auto& nt : c.tensors) detail::put_tensor(w, nt.first, nt.second);
  for (auto& nt : c.optimizer_tensors) detail::put_tensor(w, nt.first, nt.second);
  w.put_crc_since(0);
  try {
    write_file_atomic(path, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(w.bytes.data()), std::streamsize(w.bytes.size())); });
  } catch (const std::runtime_error& e) {
    throw CheckpointError(std::string("checkpoint ") + e.what());
  }
}

// Reads and checks a whole checkpoint; tensors are converted to T.
template <class T>
Checkpoint<T> read_checkpoint(const std::string& path) {
  const std::vector<unsigned char> bytes = detail::read_file_bytes(path);
  detail::ByteReader r{bytes, path};
  detail::ParsedHeader h = detail::read_header(r);
  Checkpoint<T> c;
  c.config = std::move(h.config);
  c.optimizer = std::move(h.optimizer);
  for (uint32_t i = 0; i < h.n_tensors; ++i) c.tensors.push_back(detail::get_tensor<T>(r, i));
  for (uint32_t i = 0; i < h.n_optimizer; ++i) c.optimizer_tensors.push_back(detail::get_tensor<T>(r, h.n_tensors + i));
  r.check_crc_since(0, "the whole file");
  if (r.pos != bytes.size())
    throw CheckpointError("checkpoint '" + path + "': " + std::to_string(bytes.size() - r.pos) +
                          " unexpected bytes after the trailer at byte offset " + std::to_string(r.pos));
  return c;
}

// The model config alone (header checked), to build the model before loading its tensors.
inline nlohmann::json read_checkpoint_config(const std::string& path) {
  const std::vector<unsigned char> bytes = detail::read_file_bytes(path);
  detail::ByteReader r{bytes, path};
  return detail::read_header(r).config;
}

// Saves m's named parameters, config and (optionally) the optimizer's state.
template <class T>
void save_checkpoint(const std::string& path, const Module<T>& m, const nlohmann::json& config,
                     const Adam<T>* optimizer = nullptr) {
  Checkpoint<T> c;
  c.config = config;
  for (auto& np : m.named_parameters()) c.tensors.push_back({np.first, np.second.value()});
  if (optimizer) {
    c.optimizer = optimizer->state_config();
    c.optimizer_tensors = optimizer->state_tensors();
  }
  write_checkpoint(path, c);
}

// Puts c, read from path (named in messages), into m (same names and shapes required, checked
// before anything changes) and, if given, the optimizer.
template <class T>
void apply_checkpoint(const Checkpoint<T>& c, const std::string& path, Module<T>& m, Adam<T>* optimizer = nullptr) {
  auto params = m.named_parameters();
  std::vector<const Tensor<T>*> src(params.size(), nullptr);
  for (std::size_t i = 0; i < params.size(); ++i) {
    for (auto& nt : c.tensors)
      if (nt.first == params[i].first) src[i] = &nt.second;
    if (!src[i]) throw CheckpointError("checkpoint '" + path + "': tensor '" + params[i].first + "' is missing");
    if (src[i]->shape() != params[i].second.shape())
      throw CheckpointError("checkpoint '" + path + "': tensor '" + params[i].first + "' has shape " +
                            src[i]->shape().str() + " in the file, the model expects " +
                            params[i].second.shape().str());
  }
  for (auto& nt : c.tensors) {
    bool known = false;
    for (auto& np : params) known = known || np.first == nt.first;
    if (!known) throw CheckpointError("checkpoint '" + path + "': tensor '" + nt.first + "' is not in the model");
  }
  if (optimizer && c.optimizer.is_null())
    throw CheckpointError("checkpoint '" + path + "': holds no optimizer state");
  if (optimizer) {
    try {
      optimizer->load_state(c.optimizer, c.optimizer_tensors);
    } catch (const std::runtime_error& e) {
      throw CheckpointError("checkpoint '" + path + "': " + e.what());
    }
  }
  for (std::size_t i = 0; i < params.size(); ++i) params[i].second.mutable_value() = *src[i];
}

// Reads path and puts it into m and, if given, the optimizer (apply_checkpoint). Returns the config.
template <class T>
nlohmann::json load_checkpoint(const std::string& path, Module<T>& m, Adam<T>* optimizer = nullptr) {
  const Checkpoint<T> c = read_checkpoint<T>(path);
  apply_checkpoint(c, path, m, optimizer);
  return c.config;
}

}  // namespace smf::nn
