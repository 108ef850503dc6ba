#pragma once
// A glTF 2.0 file's accessors, buffer views and buffers checked against each other before an
// importer reads them: Debian's libassimp 5.2 copies an accessor that runs past its buffer view
// (a heap overflow, tests/fuzz/reproducers/). Refuses such a file naming the element.
//   check_gltf_ranges(path)   .gltf or .glb; other files are left alone
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "smf/io/file_extension.hpp"

namespace smf {

namespace gltf_detail {
inline int64_t components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return -1;
}
inline int64_t component_bytes(int64_t c) {
  if (c == 5120 || c == 5121) return 1;
  if (c == 5122 || c == 5123) return 2;
  if (c == 5125 || c == 5126) return 4;
  return -1;
}
// j: the glTF JSON; bin_bytes: a .glb's BIN chunk length (-1: none); dir: for external buffers.
inline void check(const nlohmann::json& j, int64_t bin_bytes, const std::filesystem::path& dir, const std::string& path) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(path + ": damaged glTF: " + what); };
  auto count = [&](const char* key) { return j.contains(key) && j[key].is_array() ? int64_t(j[key].size()) : 0; };
  auto integer = [&](const nlohmann::json& o, const char* key, int64_t fallback, const std::string& where) {
    if (!o.contains(key)) {
      if (fallback < 0) fail(where + " has no " + key);
      return fallback;
    }
    if (!o[key].is_number_integer() || o[key].get<int64_t>() < 0) fail(where + "'s " + key + " is not an integer >= 0");
    return o[key].get<int64_t>();
  };
  for (int64_t b = 0; b < count("buffers"); ++b) {
    const auto& buf = j["buffers"][size_t(b)];
    const std::string where = "buffer " + std::to_string(b);
    const int64_t length = integer(buf, "byteLength", -1, where);
    int64_t have = -1;
    if (!buf.contains("uri")) have = bin_bytes;
    else if (buf["uri"].is_string()) {
      const std::string uri = buf["uri"];
      const size_t comma = uri.find(";base64,");
      if (uri.rfind("data:", 0) == 0 && comma != std::string::npos) {
        const size_t n = uri.size() - comma - 8;
        have = int64_t(n / 4 * 3) - (n >= 1 && uri.back() == '=') - (n >= 2 && uri[uri.size() - 2] == '=');
      } else if (uri.find(':') == std::string::npos) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(dir / uri, ec);
        have = ec ? -1 : int64_t(size);
      }
    }
    if (have >= 0 && have < length) fail(where + " declares " + std::to_string(length) + " bytes and holds " + std::to_string(have));
  }
  for (int64_t v = 0; v < count("bufferViews"); ++v) {
    const auto& bv = j["bufferViews"][size_t(v)];
    const std::string where = "bufferView " + std::to_string(v);
    const int64_t b = integer(bv, "buffer", -1, where), offset = integer(bv, "byteOffset", 0, where), length = integer(bv, "byteLength", -1, where);
    if (b >= count("buffers")) fail(where + " names buffer " + std::to_string(b) + " of " + std::to_string(count("buffers")));
    const int64_t buffer_length = integer(j["buffers"][size_t(b)], "byteLength", -1, "buffer " + std::to_string(b));
    if (offset > buffer_length || length > buffer_length - offset)
      fail(where + " (bytes " + std::to_string(offset) + " + " + std::to_string(length) + ") runs past buffer " + std::to_string(b) + " (" +
           std::to_string(buffer_length) + " bytes)");
  }
  for (int64_t a = 0; a < count("accessors"); ++a) {
    const auto& acc = j["accessors"][size_t(a)];
    const std::string where = "accessor " + std::to_string(a);
    if (!acc.contains("bufferView")) continue;  // all zeros (or sparse only): nothing is read
    const int64_t v = integer(acc, "bufferView", -1, where), offset = integer(acc, "byteOffset", 0, where), n = integer(acc, "count", -1, where);
    if (v >= count("bufferViews")) fail(where + " names bufferView " + std::to_string(v) + " of " + std::to_string(count("bufferViews")));
    const auto& bv = j["bufferViews"][size_t(v)];
    const int64_t comps = components(acc.value("type", std::string())), bytes = component_bytes(integer(acc, "componentType", -1, where));
    if (comps < 0 || bytes < 0) fail(where + " has an unknown type or componentType");
    const int64_t element = comps * bytes, stride = integer(bv, "byteStride", element, "bufferView " + std::to_string(v));
    const int64_t view_length = integer(bv, "byteLength", -1, "bufferView " + std::to_string(v));
    // in this order, so that no sum or product can overflow: offset, element and stride are each checked first
    if (n > 0 && (offset > view_length || element > view_length - offset || n - 1 > (view_length - offset - element) / std::max<int64_t>(stride, 1)))
      fail(where + " (" + std::to_string(n) + " elements of " + std::to_string(element) + " bytes, stride " + std::to_string(stride) +
           ", offset " + std::to_string(offset) + ") runs past bufferView " + std::to_string(v) + " (" + std::to_string(view_length) + " bytes)");
  }
}
}  // namespace gltf_detail

inline void check_gltf_ranges(const std::string& path) {
  const std::string ext = file_extension(path);
  if (ext != ".gltf" && ext != ".glb") return;
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // the importer says it cannot open it
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  nlohmann::json j;
  int64_t bin = -1;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {  // .glb: header, JSON chunk, optional BIN chunk
    auto u32 = [&](size_t at) {
      if (at + 4 > bytes.size()) throw std::invalid_argument(path + ": damaged glTF: the binary container is cut short");
      return uint32_t(uint8_t(bytes[at])) | uint32_t(uint8_t(bytes[at + 1])) << 8 | uint32_t(uint8_t(bytes[at + 2])) << 16 |
             uint32_t(uint8_t(bytes[at + 3])) << 24;
    };
    const size_t json_length = u32(12);
    if (20 + json_length > bytes.size()) throw std::invalid_argument(path + ": damaged glTF: its JSON chunk runs past the file");
    j = nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + ptrdiff_t(json_length), nullptr, false);
    const size_t bin_at = 20 + json_length;
    if (bin_at + 8 <= bytes.size()) bin = std::min<int64_t>(u32(bin_at), int64_t(bytes.size() - bin_at - 8));
  } else {
    j = nlohmann::json::parse(bytes, nullptr, false);
  }
  if (j.is_discarded() || !j.is_object()) return;  // not JSON: the importer gives its own error
  gltf_detail::check(j, bin, dir, path);
}

}  // namespace smf
