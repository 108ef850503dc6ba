#pragma once
// A COLLADA (.dae) file's counts, offsets and index lists checked against each other before an
// importer reads them. Debian's libassimp 5.2 trusts them: a stray byte in a <p> list makes it
// append indices without end, a count, a vcount or an input offset of 2e9 makes it allocate
// gigabytes, a stride of 2e9 reads far out of bounds (the assimp_dae fuzzer, tests/fuzz/reproducers/).
// Refuses such a file naming the element and its line.
//   check_collada_counts(path)   .dae; other files are left alone
// Checked: every *_array has a count, the number of values it holds; the index lists (<p>, <v>,
// <vcount>, <h>, <int_array>) hold integers only, in [0, 2^31) where they index; an <accessor>
// stays inside its array; a primitive's (<triangles>, <polylist>, <vertex_weights>, ...) input
// offsets are below its number of inputs, its count agrees with its index lists, and each index
// is below the element count of the source its input names; elements nest at most 256 deep.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/formats/xml_elements.hpp"
#include "smf/io/file_extension.hpp"

namespace smf {

namespace collada_detail {

// Checks one document; fail(element, what) throws.
class Checker {
 public:
  Checker(const std::vector<XmlElement>& elements, const std::string& path) : el_(elements), path_(path) {
    for (size_t i = 0; i < el_.size(); ++i) {
      auto id = el_[i].attributes.find("id");
      if (id == el_[i].attributes.end()) continue;
      if (is_array(el_[i].name)) array_by_id_[id->second] = int(i);
      if (el_[i].name == "source" || el_[i].name == "vertices") source_by_id_[id->second] = int(i);
    }
  }

  void run() const {
    for (const XmlElement& e : el_) {  // first, so that a damaged list is named as such
      if (is_index_list(e.name)) integers(e, e.name != "int_array");
      if (e.name == "float_array") numbers(e);
    }
    for (const XmlElement& e : el_) {
      if (is_array(e.name)) {  // the count is required: libassimp reads an array without one through a null pointer
        const int64_t n = attribute(e, "count", -1), held = tokens(e.text);
        if (n != held) fail(e, "says count " + std::to_string(n) + " but holds " + std::to_string(held) + " values");
      }
      if (e.name == "accessor") accessor(e);
      if (is_primitive(e.name)) primitive(e);
    }
  }

 private:
  static bool is_array(const std::string& n) {
    return n == "float_array" || n == "int_array" || n == "bool_array" || n == "Name_array" || n == "IDREF_array" ||
           n == "SIDREF_array" || n == "token_array";
  }
  static bool is_index_list(const std::string& n) { return n == "p" || n == "v" || n == "vcount" || n == "h" || n == "int_array"; }
  static bool is_primitive(const std::string& n) {
    return n == "triangles" || n == "polylist" || n == "polygons" || n == "lines" || n == "linestrips" || n == "tristrips" ||
           n == "trifans" || n == "vertex_weights";
  }
  [[noreturn]] void fail(const XmlElement& e, const std::string& what) const {
    throw std::invalid_argument(path_ + ": damaged COLLADA: <" + e.name + "> on line " + std::to_string(e.line) + " " + what);
  }
  static int64_t tokens(const std::string& t) {
    int64_t n = 0;
    for (size_t i = 0; i < t.size(); ++i)
      n += !is_xml_space(t[i]) && (i == 0 || is_xml_space(t[i - 1]));
    return n;
  }
  // e's values as integers; index: each in [0, 2^31)
  std::vector<int64_t> integers(const XmlElement& e, bool index) const {
    std::vector<int64_t> v;
    const std::string& t = e.text;
    for (size_t i = 0; i < t.size();) {
      if (is_xml_space(t[i])) { ++i; continue; }
      size_t j = i + (t[i] == '-' || t[i] == '+');
      int64_t x = 0;
      const size_t digits = j;
      for (; j < t.size() && std::isdigit(static_cast<unsigned char>(t[j])); ++j)
        if ((x = x * 10 + (t[j] - '0')) > (int64_t(1) << 31)) fail(e, "holds a number beyond 2^31 (" + printable_bytes(t.substr(i, 12)) + "...)");
      if (j == digits || (j < t.size() && !is_xml_space(t[j])))
        fail(e, "holds '" + printable_bytes(t.substr(i, std::min<size_t>(j + 1, t.size()) - i)) + "', not an integer (value " + std::to_string(v.size()) + ")");
      if (t[i] == '-') x = -x;
      if (index && (x < 0 || x >= (int64_t(1) << 31))) fail(e, "holds index " + std::to_string(x) + " outside [0, 2^31)");
      v.push_back(x);
      i = j;
    }
    return v;
  }
  // e's text: decimal numbers (NaN and INF spelt out; a comma for the point, as some exporters
  // write it) between XML white space, nothing else
  void numbers(const XmlElement& e) const {
    const std::string& t = e.text;
    for (size_t i = 0; i < t.size(); ++i)
      if (!is_xml_space(t[i]) && (t[i] == 0 || !std::strchr("0123456789+-.,eEnNaAiIfF", t[i])))
        fail(e, "holds '" + printable_bytes(t.substr(i, 1)) + "' in its numbers (character " + std::to_string(i) + ")");
  }
  // e's attribute key as an integer in [0, 2^31); fallback where it is absent (< 0: required)
  int64_t attribute(const XmlElement& e, const std::string& key, int64_t fallback) const {
    const auto it = e.attributes.find(key);
    if (it == e.attributes.end()) {
      if (fallback < 0) fail(e, "has no " + key);
      return fallback;
    }
    const std::string& s = it->second;
    int64_t x = 0;
    auto bad = [&] { fail(e, "has " + key + " '" + printable_bytes(s.substr(0, 24)) + "', not an integer in [0, 2^31)"); };
    if (s.empty() || s.size() > 10) bad();
    for (char c : s) {
      if (!std::isdigit(static_cast<unsigned char>(c))) bad();
      x = x * 10 + (c - '0');
    }
    if (x >= (int64_t(1) << 31)) fail(e, "has " + key + " " + s + ", beyond 2^31");
    return x;
  }
  std::vector<const XmlElement*> children(const XmlElement& e, const std::string& name) const {
    std::vector<const XmlElement*> c;
    for (int i : e.children)
      if (el_[size_t(i)].name == name) c.push_back(&el_[size_t(i)]);
    return c;
  }

  void accessor(const XmlElement& e) const {
    const int64_t count = attribute(e, "count", -1), stride = attribute(e, "stride", 1), offset = attribute(e, "offset", 0);
    if (stride < 1) fail(e, "has stride 0");
    const auto src = e.attributes.find("source");
    if (src == e.attributes.end() || src->second.empty() || src->second[0] != '#') return;
    const auto a = array_by_id_.find(src->second.substr(1));
    if (a == array_by_id_.end()) return;  // the importer says it is missing
    const XmlElement& array = el_[size_t(a->second)];
    const int64_t held = tokens(array.text), params = std::max<int64_t>(1, int64_t(children(e, "param").size()));
    if (count > 0 && offset + (count - 1) * stride + params > held)
      fail(e, "reads " + std::to_string(count) + " elements of stride " + std::to_string(stride) + " from offset " + std::to_string(offset) +
                  ", past the " + std::to_string(held) + " values of " + printable_bytes(src->second));
  }

  // How many elements the input source `ref` ("#id") has: its accessor's count; for <vertices>,
  // the fewest of its own inputs' sources. -1: unknown (not found: the importer's to refuse).
  int64_t elements_of(const std::string& ref, int depth = 0) const {
    if (ref.size() < 2 || ref[0] != '#' || depth > 2) return -1;
    const auto it = source_by_id_.find(ref.substr(1));
    if (it == source_by_id_.end()) return -1;
    const XmlElement& src = el_[size_t(it->second)];
    int64_t n = -1;
    if (src.name == "vertices") {
      for (const XmlElement* in : children(src, "input")) {
        const auto r = in->attributes.find("source");
        const int64_t m = r == in->attributes.end() ? -1 : elements_of(r->second, depth + 1);
        if (m >= 0 && (n < 0 || m < n)) n = m;
      }
      return n;
    }
    for (const XmlElement* t : children(src, "technique_common"))
      for (const XmlElement* a : children(*t, "accessor")) n = attribute(*a, "count", -1);
    return n;
  }

  void primitive(const XmlElement& e) const {
    const auto inputs = children(e, "input");
    std::vector<int64_t> offsets;
    int64_t stride = 0;
    for (const XmlElement* in : inputs) {
      offsets.push_back(attribute(*in, "offset", e.name == "vertex_weights" ? -1 : 0));
      if (offsets.back() >= int64_t(inputs.size()))
        fail(*in, "has offset " + std::to_string(offsets.back()) + " but <" + e.name + "> on line " + std::to_string(e.line) + " has " +
                      std::to_string(inputs.size()) + " inputs");
      stride = std::max(stride, offsets.back() + 1);
      attribute(*in, "set", 0);
    }
    const int64_t count = attribute(e, "count", -1);
    if (stride == 0) return;  // no inputs: nothing the lists could index
    const auto lists = children(e, e.name == "vertex_weights" ? "v" : "p");
    std::vector<std::vector<int64_t>> index;  // each list's values, parsed once
    int64_t indices = 0;
    for (const XmlElement* p : lists) {
      index.push_back(integers(*p, true));
      const int64_t n = int64_t(index.back().size());
      if (n % stride) fail(*p, "holds " + std::to_string(n) + " indices, not a multiple of its " + std::to_string(stride) + " inputs");
      indices += n;
    }
    const int64_t vertices = indices / stride;
    for (size_t i = 0; i < inputs.size(); ++i) {  // every index inside the source it indexes
      const auto r = inputs[i]->attributes.find("source");
      const int64_t limit = r == inputs[i]->attributes.end() ? -1 : elements_of(r->second);
      if (limit < 0) continue;
      for (size_t l = 0; l < lists.size(); ++l)
        for (size_t k = size_t(offsets[i]); k < index[l].size(); k += size_t(stride))
          if (index[l][k] >= limit)
            fail(*lists[l], "holds index " + std::to_string(index[l][k]) + " (value " + std::to_string(k) + ") for input " +
                                printable_bytes(inputs[i]->attributes.count("semantic") ? inputs[i]->attributes.at("semantic") : "?") +
                                ", whose source " + printable_bytes(r->second) + " has " + std::to_string(limit) + " elements");
    }
    if (e.name == "polylist" || e.name == "vertex_weights") {
      const auto vcount = children(e, "vcount");
      std::vector<int64_t> per = vcount.empty() ? std::vector<int64_t>{} : integers(*vcount[0], true);
      int64_t sum = 0;
      for (int64_t c : per) sum += c;
      if (int64_t(per.size()) != count) fail(e, "has count " + std::to_string(count) + " but " + std::to_string(per.size()) + " vcount values");
      if (sum != vertices)
        fail(e, "has vcount values that add up to " + std::to_string(sum) + " but index lists for " + std::to_string(vertices));
    } else if (e.name == "triangles" || e.name == "lines") {
      const int64_t corners = e.name == "triangles" ? 3 : 2;
      if (!lists.empty() && count * corners != vertices)
        fail(e, "has count " + std::to_string(count) + " but index lists for " + std::to_string(vertices) + " vertices (" +
                    std::to_string(count * corners) + " expected)");
    } else {  // polygons, linestrips, tristrips, trifans: one <p> (or <ph>) each
      const int64_t n = int64_t(lists.size() + children(e, "ph").size());
      if (n != count) fail(e, "has count " + std::to_string(count) + " but " + std::to_string(n) + " index lists");
    }
  }

  const std::vector<XmlElement>& el_;
  const std::string& path_;
  std::map<std::string, int> array_by_id_, source_by_id_;
};

}  // namespace collada_detail

inline void check_collada_counts(const std::string& path) {
  if (file_extension(path) != ".dae") return;
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // the importer says it cannot open it
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  // Behind a UTF-16 byte order mark both readings are checked: which one an importer takes is its
  // own affair (libassimp read a 0xFE 0xFF-led file as 8-bit text: the fuzzer's out-of-memory).
  std::vector<std::string> readings{bytes};
  if (utf16_byte_order_mark(bytes)) readings.push_back(utf16_as_text(bytes));
  for (const std::string& text : readings) {
    std::vector<XmlElement> elements;
    const XmlScan scan = scan_xml(text, elements, 256);
    if (scan.too_deep >= 0) {
      const XmlElement& e = elements[size_t(scan.too_deep)];
      throw std::invalid_argument(path + ": damaged COLLADA: <" + printable_bytes(e.name) + "> on line " + std::to_string(e.line) +
                                  " nests deeper than 256 elements");
    }
    if (scan.followed) collada_detail::Checker(elements, path).run();
  }  // XML the scan does not follow is the importer's to refuse
}

}  // namespace smf
