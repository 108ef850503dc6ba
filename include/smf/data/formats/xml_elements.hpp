#pragma once
// Just enough of XML to check a file's numbers before a library reads it (collada_counts.hpp): the
// element tree with each element's attributes, direct text and line; comments, CDATA,
// declarations and processing instructions skipped. Not a validating parser: a document it cannot
// follow is reported as such and left to the reader that would refuse it.
//   std::vector<XmlElement> e;  XmlScan r = scan_xml(text, e, 256);
//   r.followed  false: the scan lost its way (an unquoted attribute, an unclosed comment, ...)
//   r.too_deep  the first element nested deeper than the limit (then e stops there), or -1
// Helpers for messages and encodings: is_xml_space, printable_bytes (bytes outside ASCII as \xHH),
// utf16_byte_order_mark and utf16_as_text.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace smf {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;            // the character data directly inside it
  std::vector<int> children;   // indices into the element list
  int line = 0;
};

// XML's white space; a vertical tab or form feed is none (and stops libassimp's list reader dead).
inline bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// s with every byte outside printable ASCII written as \xHH, for a message.
inline std::string printable_bytes(const std::string& s) {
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

struct XmlScan {
  bool followed = true;
  int too_deep = -1;
};

// s -> out, the elements in document order (children by index). CDATA's text is not kept.
inline XmlScan scan_xml(const std::string& s, std::vector<XmlElement>& out, size_t max_depth) {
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
    if (s.compare(i, 4, "<!--") == 0) { if (!skip_past("-->")) return {false, -1}; continue; }
    if (s.compare(i, 9, "<![CDATA[") == 0) { if (!skip_past("]]>")) return {false, -1}; continue; }
    if (s.compare(i, 2, "<?") == 0) { if (!skip_past("?>")) return {false, -1}; continue; }
    if (s.compare(i, 2, "<!") == 0 || s.compare(i, 2, "</") == 0) {
      const bool closing = s[i + 1] == '/';
      if (!skip_past(">")) return {false, -1};
      if (closing && !open.empty()) open.pop_back();
      continue;
    }
    XmlElement e;
    e.line = line_at(i);
    size_t k = i + 1;
    while (k < s.size() && !is_xml_space(s[k]) && s[k] != '>' && s[k] != '/') e.name += s[k++];
    for (;;) {  // attributes: name = "value" or 'value'
      while (k < s.size() && is_xml_space(s[k])) ++k;
      if (k >= s.size()) return {false, -1};
      if (s[k] == '>' || s.compare(k, 2, "/>") == 0) break;
      std::string name;
      while (k < s.size() && s[k] != '=' && s[k] != '>' && !is_xml_space(s[k])) name += s[k++];
      while (k < s.size() && is_xml_space(s[k])) ++k;
      if (k >= s.size() || s[k] != '=') return {false, -1};
      ++k;
      while (k < s.size() && is_xml_space(s[k])) ++k;
      if (k >= s.size() || (s[k] != '"' && s[k] != '\'')) return {false, -1};
      const size_t close = s.find(s[k], k + 1);
      if (close == std::string::npos) return {false, -1};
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
      if (open.size() > max_depth) return {true, id};
    }
  }
  return {true, -1};
}

}  // namespace smf
