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
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace smf {

namespace collada_detail {

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;            // the character data directly inside it
  std::vector<int> children;   // indices into the element list
  int line = 0;
};

// XML's white space; a vertical tab or form feed is none (and stops assimp's list reader dead).
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// s with every byte outside printable ASCII written as \xHH, for a message.
inline std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 32 && c < 127) { out += char(c); continue; }
    const char* hex = "0123456789ABCDEF";
    out += "\\x", out += hex[c >> 4], out += hex[c & 15];
  }
  return out;
}

// 0xFF 0xFE (UTF-16 LE) or 0xFE 0xFF (BE), or 0 where s opens with neither.
inline int utf16_byte_order_mark(const std::string& s) {
  if (s.size() < 2) return 0;
  const uint8_t a = uint8_t(s[0]), b = uint8_t(s[1]);
  return a == 0xFF && b == 0xFE ? 1 : a == 0xFE && b == 0xFF ? 2 : 0;
}

// A UTF-16 document behind its byte order mark as 8-bit text, every code unit above ASCII as '?'
// (no element name, number or attribute checked here needs one).
inline std::string utf16_as_text(const std::string& s) {
  const bool le = utf16_byte_order_mark(s) == 1;
  std::string out;
  for (size_t i = 2; i + 1 < s.size(); i += 2) {
    const unsigned u = le ? uint8_t(s[i]) | unsigned(uint8_t(s[i + 1])) << 8 : unsigned(uint8_t(s[i])) << 8 | uint8_t(s[i + 1]);
    out += u < 128 ? char(u) : '?';
  }
  return out;
}

// The element tree of an XML document: comments, CDATA, declarations and processing instructions
// skipped (CDATA's text is not index data in COLLADA). A document the scan cannot follow is left
// to the importer: returns false.
inline bool parse(const std::string& s, std::vector<Element>& out, const std::string& path) {
  std::vector<int> open;
  int line = 1;
  size_t i = 0, counted = 0;
  auto line_at = [&](size_t at) {
    for (; counted < at && counted < s.size(); ++counted) line += s[counted] == '\n';
    return line;
  };
  auto skip_past = [&](const char* end) {
    const size_t e = s.find(end, i);
    if (e == std::string::npos) return false;
    i = e + std::char_traits<char>::length(end);
    return true;
  };
  while (i < s.size()) {
    const size_t lt = s.find('<', i);
    if (!open.empty()) out[size_t(open.back())].text.append(s, i, (lt == std::string::npos ? s.size() : lt) - i);
    if (lt == std::string::npos) break;
    i = lt;
    if (s.compare(i, 4, "<!--") == 0) { if (!skip_past("-->")) return false; continue; }
    if (s.compare(i, 9, "<![CDATA[") == 0) { if (!skip_past("]]>")) return false; continue; }
    if (s.compare(i, 2, "<?") == 0) { if (!skip_past("?>")) return false; continue; }
    if (s.compare(i, 2, "<!") == 0 || s.compare(i, 2, "</") == 0) {
      const bool closing = s[i + 1] == '/';
      if (!skip_past(">")) return false;
      if (closing && !open.empty()) open.pop_back();
      continue;
    }
    Element e;
    e.line = line_at(i);
    size_t k = i + 1;
    while (k < s.size() && !is_space(s[k]) && s[k] != '>' && s[k] != '/') e.name += s[k++];
    for (;;) {  // attributes: name = "value" or 'value'
      while (k < s.size() && is_space(s[k])) ++k;
      if (k >= s.size()) return false;
      if (s[k] == '>' || s.compare(k, 2, "/>") == 0) break;
      std::string name;
      while (k < s.size() && s[k] != '=' && s[k] != '>' && !is_space(s[k])) name += s[k++];
      while (k < s.size() && is_space(s[k])) ++k;
      if (k >= s.size() || s[k] != '=') return false;
      ++k;
      while (k < s.size() && is_space(s[k])) ++k;
      if (k >= s.size() || (s[k] != '"' && s[k] != '\'')) return false;
      const size_t close = s.find(s[k], k + 1);
      if (close == std::string::npos) return false;
      e.attributes[name] = s.substr(k + 1, close - k - 1);
      k = close + 1;
    }
    const bool empty = s[k] == '/';
    i = k + (empty ? 2 : 1);
    const int id = int(out.size());
    if (!open.empty()) out[size_t(open.back())].children.push_back(id);
    out.push_back(std::move(e));
    if (!empty) {
      open.push_back(id);
      if (open.size() > 256)
        throw std::invalid_argument(path + ": damaged COLLADA: <" + out.back().name + "> on line " + std::to_string(out.back().line) +
                                    " nests deeper than 256 elements");
    }
  }
  return true;
}

// Checks one document; fail(element, what) throws.
class Checker {
 public:
  Checker(const std::vector<Element>& elements, const std::string& path) : el_(elements), path_(path) {
    for (size_t i = 0; i < el_.size(); ++i) {
      auto id = el_[i].attributes.find("id");
      if (id == el_[i].attributes.end()) continue;
      if (is_array(el_[i].name)) array_by_id_[id->second] = int(i);
      if (el_[i].name == "source" || el_[i].name == "vertices") source_by_id_[id->second] = int(i);
    }
  }

  void run() const {
    for (const Element& e : el_) {  // first, so that a damaged list is named as such
      if (is_index_list(e.name)) integers(e, e.name != "int_array");
      if (e.name == "float_array") numbers(e);
    }
    for (const Element& e : el_) {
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
  [[noreturn]] void fail(const Element& e, const std::string& what) const {
    throw std::invalid_argument(path_ + ": damaged COLLADA: <" + e.name + "> on line " + std::to_string(e.line) + " " + what);
  }
  static int64_t tokens(const std::string& t) {
    int64_t n = 0;
    for (size_t i = 0; i < t.size(); ++i)
      n += !is_space(t[i]) && (i == 0 || is_space(t[i - 1]));
    return n;
  }
  // e's values as integers; index: each in [0, 2^31)
  std::vector<int64_t> integers(const Element& e, bool index) const {
    std::vector<int64_t> v;
    const std::string& t = e.text;
    for (size_t i = 0; i < t.size();) {
      if (is_space(t[i])) { ++i; continue; }
      size_t j = i + (t[i] == '-' || t[i] == '+');
      int64_t x = 0;
      const size_t digits = j;
      for (; j < t.size() && std::isdigit(static_cast<unsigned char>(t[j])); ++j)
        if ((x = x * 10 + (t[j] - '0')) > (int64_t(1) << 31)) fail(e, "holds a number beyond 2^31 (" + printable(t.substr(i, 12)) + "...)");
      if (j == digits || (j < t.size() && !is_space(t[j])))
        fail(e, "holds '" + printable(t.substr(i, std::min<size_t>(j + 1, t.size()) - i)) + "', not an integer (value " + std::to_string(v.size()) + ")");
      if (t[i] == '-') x = -x;
      if (index && (x < 0 || x >= (int64_t(1) << 31))) fail(e, "holds index " + std::to_string(x) + " outside [0, 2^31)");
      v.push_back(x);
      i = j;
    }
    return v;
  }
  // e's text: decimal numbers (NaN and INF spelt out; a comma for the point, as some exporters
  // write it) between XML white space, nothing else
  void numbers(const Element& e) const {
    const std::string& t = e.text;
    for (size_t i = 0; i < t.size(); ++i)
      if (!is_space(t[i]) && (t[i] == 0 || !std::strchr("0123456789+-.,eEnNaAiIfF", t[i])))
        fail(e, "holds '" + printable(t.substr(i, 1)) + "' in its numbers (character " + std::to_string(i) + ")");
  }
  // e's attribute key as an integer in [0, 2^31); fallback where it is absent (< 0: required)
  int64_t attribute(const Element& e, const std::string& key, int64_t fallback) const {
    const auto it = e.attributes.find(key);
    if (it == e.attributes.end()) {
      if (fallback < 0) fail(e, "has no " + key);
      return fallback;
    }
    const std::string& s = it->second;
    int64_t x = 0;
    auto bad = [&] { fail(e, "has " + key + " '" + printable(s.substr(0, 24)) + "', not an integer in [0, 2^31)"); };
    if (s.empty() || s.size() > 10) bad();
    for (char c : s) {
      if (!std::isdigit(static_cast<unsigned char>(c))) bad();
      x = x * 10 + (c - '0');
    }
    if (x >= (int64_t(1) << 31)) fail(e, "has " + key + " " + s + ", beyond 2^31");
    return x;
  }
  std::vector<const Element*> children(const Element& e, const std::string& name) const {
    std::vector<const Element*> c;
    for (int i : e.children)
      if (el_[size_t(i)].name == name) c.push_back(&el_[size_t(i)]);
    return c;
  }

  void accessor(const Element& e) const {
    const int64_t count = attribute(e, "count", -1), stride = attribute(e, "stride", 1), offset = attribute(e, "offset", 0);
    if (stride < 1) fail(e, "has stride 0");
    const auto src = e.attributes.find("source");
    if (src == e.attributes.end() || src->second.empty() || src->second[0] != '#') return;
    const auto a = array_by_id_.find(src->second.substr(1));
    if (a == array_by_id_.end()) return;  // the importer says it is missing
    const Element& array = el_[size_t(a->second)];
    const int64_t held = tokens(array.text), params = std::max<int64_t>(1, int64_t(children(e, "param").size()));
    if (count > 0 && offset + (count - 1) * stride + params > held)
      fail(e, "reads " + std::to_string(count) + " elements of stride " + std::to_string(stride) + " from offset " + std::to_string(offset) +
                  ", past the " + std::to_string(held) + " values of " + printable(src->second));
  }

  // How many elements the input source `ref` ("#id") has: its accessor's count; for <vertices>,
  // the fewest of its own inputs' sources. -1: unknown (not found: the importer's to refuse).
  int64_t elements_of(const std::string& ref, int depth = 0) const {
    if (ref.size() < 2 || ref[0] != '#' || depth > 2) return -1;
    const auto it = source_by_id_.find(ref.substr(1));
    if (it == source_by_id_.end()) return -1;
    const Element& src = el_[size_t(it->second)];
    int64_t n = -1;
    if (src.name == "vertices") {
      for (const Element* in : children(src, "input")) {
        const auto r = in->attributes.find("source");
        const int64_t m = r == in->attributes.end() ? -1 : elements_of(r->second, depth + 1);
        if (m >= 0 && (n < 0 || m < n)) n = m;
      }
      return n;
    }
    for (const Element* t : children(src, "technique_common"))
      for (const Element* a : children(*t, "accessor")) n = attribute(*a, "count", -1);
    return n;
  }

  void primitive(const Element& e) const {
    const auto inputs = children(e, "input");
    int64_t stride = 0;
    for (const Element* in : inputs) {
      const int64_t offset = attribute(*in, "offset", e.name == "vertex_weights" ? -1 : 0);
      if (offset >= int64_t(inputs.size()))
        fail(*in, "has offset " + std::to_string(offset) + " but <" + e.name + "> on line " + std::to_string(e.line) + " has " +
                      std::to_string(inputs.size()) + " inputs");
      stride = std::max(stride, offset + 1);
      attribute(*in, "set", 0);
    }
    const int64_t count = attribute(e, "count", -1);
    if (stride == 0) return;  // no inputs: nothing the lists could index
    const auto lists = children(e, e.name == "vertex_weights" ? "v" : "p");
    int64_t indices = 0;
    for (const Element* p : lists) {
      const int64_t n = tokens(p->text);
      if (n % stride) fail(*p, "holds " + std::to_string(n) + " indices, not a multiple of its " + std::to_string(stride) + " inputs");
      indices += n;
    }
    const int64_t vertices = indices / stride;
    for (const Element* in : inputs) {  // every index inside the source it indexes
      const auto r = in->attributes.find("source");
      const int64_t limit = r == in->attributes.end() ? -1 : elements_of(r->second), offset = attribute(*in, "offset", 0);
      if (limit < 0) continue;
      for (const Element* p : lists) {
        const std::vector<int64_t> index = integers(*p, true);
        for (size_t k = size_t(offset); k < index.size(); k += size_t(stride))
          if (index[k] >= limit)
            fail(*p, "holds index " + std::to_string(index[k]) + " (value " + std::to_string(k) + ") for input " +
                         printable(in->attributes.count("semantic") ? in->attributes.at("semantic") : "?") + ", whose source " + printable(r->second) +
                         " has " + std::to_string(limit) + " elements");
      }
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

  const std::vector<Element>& el_;
  const std::string& path_;
  std::map<std::string, int> array_by_id_, source_by_id_;
};

}  // namespace collada_detail

inline void check_collada_counts(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".dae") return;
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // the importer says it cannot open it
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  // Behind a UTF-16 byte order mark both readings are checked: which one an importer takes is its
  // own affair (libassimp read a 0xFE 0xFF-led file as 8-bit text: the fuzzer's out-of-memory).
  std::vector<std::string> readings{bytes};
  if (collada_detail::utf16_byte_order_mark(bytes)) readings.push_back(collada_detail::utf16_as_text(bytes));
  for (const std::string& text : readings) {
    std::vector<collada_detail::Element> elements;
    if (collada_detail::parse(text, elements, path)) collada_detail::Checker(elements, path).run();
  }  // XML the scan does not follow is the importer's to refuse
}

}  // namespace smf
