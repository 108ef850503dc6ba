#pragma once
// A line plot written as a PNG with no image library: a palette canvas, Bresenham lines, a 5x7
// bitmap font (digits, letters shown upper-case, a little punctuation) and a PNG encoder using
// zlib "stored" (uncompressed) deflate blocks, which every PNG reader accepts. 8-bit palette
// indices keep a 960x480 plot near 460 KB.
//   write_line_plot_png(path, {{"SMF", x, y}, ...}, options)   written atomically
// The y axis starts at 0 when every value is >= 0 (errors); ticks at 1, 2, 5 x 10^k. The y label
// is written above the axis, horizontally.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/atomic_file.hpp"
#include "smf/io/bytes.hpp"

namespace smf {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
};

struct PlotOptions {
  int width = 960, height = 480;
  std::string title, x_label, y_label;
  double y_max = NAN;  // finite: the axis stops there and larger values are drawn at the top edge
};

namespace png_plot_detail {

struct Glyph {
  char c;
  uint8_t rows[7];  // 5 bits each, most significant = leftmost
};
// clang-format off
inline const std::vector<Glyph>& font() {
  static const std::vector<Glyph> f = {
    {' ', {0, 0, 0, 0, 0, 0, 0}},
    {'0', {0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110}}, {'1', {0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}},
    {'2', {0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111}}, {'3', {0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110}},
    {'4', {0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010}}, {'5', {0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110}},
    {'6', {0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110}}, {'7', {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000}},
    {'8', {0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110}}, {'9', {0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100}},
    {'A', {0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001}}, {'B', {0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110}},
    {'C', {0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110}}, {'D', {0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100}},
    {'E', {0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111}}, {'F', {0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000}},
    {'G', {0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111}}, {'H', {0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001}},
    {'I', {0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}}, {'J', {0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100}},
    {'K', {0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001}}, {'L', {0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111}},
    {'M', {0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001}}, {'N', {0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001}},
    {'O', {0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110}}, {'P', {0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000}},
    {'Q', {0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101}}, {'R', {0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001}},
    {'S', {0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110}}, {'T', {0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100}},
    {'U', {0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110}}, {'V', {0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100}},
    {'W', {0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010}}, {'X', {0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001}},
    {'Y', {0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100}}, {'Z', {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111}},
    {'.', {0, 0, 0, 0, 0, 0b01100, 0b01100}},                               {'-', {0, 0, 0, 0b11111, 0, 0, 0}},
    {'(', {0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010}}, {')', {0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000}},
    {':', {0, 0b01100, 0b01100, 0, 0b01100, 0b01100, 0}},                   {'/', {0, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0}},
    {'%', {0b11000, 0b11001, 0b00010, 0b00100, 0b01000, 0b10011, 0b00011}}, {'_', {0, 0, 0, 0, 0, 0, 0b11111}},
    {',', {0, 0, 0, 0, 0b01100, 0b00100, 0b01000}},                         {'+', {0, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0}},
    {'=', {0, 0, 0b11111, 0, 0b11111, 0, 0}},                               {'>', {0b01000, 0b00100, 0b00010, 0b00001, 0b00010, 0b00100, 0b01000}},
    {'<', {0b00010, 0b00100, 0b01000, 0b10000, 0b01000, 0b00100, 0b00010}},
  };
  return f;
}
// clang-format on

// white, black, grid grey, then series colours (matplotlib's tab10)
constexpr uint8_t kWhite = 0, kBlack = 1, kGrey = 2, kFirstSeries = 3;
inline const std::vector<std::array<uint8_t, 3>>& palette() {
  static const std::vector<std::array<uint8_t, 3>> p = {
      {255, 255, 255}, {0, 0, 0},      {220, 220, 220}, {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
      {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return p;
}

struct Canvas {
  int w, h;
  std::vector<uint8_t> px;
  Canvas(int w_, int h_) : w(w_), h(h_), px(size_t(w_) * size_t(h_), kWhite) {}
  void set(int x, int y, uint8_t c) {
    if (x >= 0 && y >= 0 && x < w && y < h) px[size_t(y) * size_t(w) + size_t(x)] = c;
  }
  void line(int x0, int y0, int x1, int y1, uint8_t c, int thick = 1) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    for (int err = dx + dy;;) {
      for (int a = 0; a < thick; ++a)
        for (int b = 0; b < thick; ++b) set(x0 + a, y0 + b, c);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }
  // Text with its top-left corner at (x, y), glyphs scaled by s; returns the width drawn.
  int text(int x, int y, const std::string& str, uint8_t c, int s = 2) {
    int pen = 0;
    for (char ch : str) {
      const char u = char(std::toupper(static_cast<unsigned char>(ch)));
      const Glyph* g = nullptr;
      for (const Glyph& f : font())
        if (f.c == u) g = &f;
      if (g)
        for (int r = 0; r < 7; ++r)
          for (int col = 0; col < 5; ++col)
            if (g->rows[r] >> (4 - col) & 1)
              for (int a = 0; a < s; ++a)
                for (int b = 0; b < s; ++b) set(x + pen + col * s + a, y + r * s + b, c);
      pen += 6 * s;
    }
    return pen;
  }
};
inline int text_width(const std::string& s, int scale = 2) { return int(s.size()) * 6 * scale; }

inline void put32(std::vector<uint8_t>& b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(v >> s));
}

inline void chunk(std::ostream& out, const char* type, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> b;
  put32(b, uint32_t(data.size()));
  b.insert(b.end(), type, type + 4);
  b.insert(b.end(), data.begin(), data.end());
  put32(b, crc32(b.data() + 4, b.size() - 4));
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// The canvas as an 8-bit palette PNG (the plot palette unless `pal`, up to 256 colours, is given);
// IDAT is a zlib stream of stored deflate blocks.
inline void write_png(std::ostream& out, const Canvas& c, const std::vector<std::array<uint8_t, 3>>& pal = palette()) {
  static const uint8_t signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  out.write(reinterpret_cast<const char*>(signature), 8);
  std::vector<uint8_t> ihdr;
  put32(ihdr, uint32_t(c.w)), put32(ihdr, uint32_t(c.h));
  ihdr.insert(ihdr.end(), {8, 3, 0, 0, 0});  // bit depth 8, palette, deflate, filter 0, no interlace
  chunk(out, "IHDR", ihdr);
  std::vector<uint8_t> plte;
  for (const auto& rgb : pal) plte.insert(plte.end(), rgb.begin(), rgb.end());
  chunk(out, "PLTE", plte);
  std::vector<uint8_t> raw;  // each row: filter type 0, then its indices
  raw.reserve(size_t(c.h) * size_t(c.w + 1));
  for (int y = 0; y < c.h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), c.px.begin() + ptrdiff_t(y) * c.w, c.px.begin() + ptrdiff_t(y + 1) * c.w);
  }
  std::vector<uint8_t> z = {0x78, 0x01};
  for (size_t at = 0; at < raw.size();) {
    const size_t n = std::min<size_t>(65535, raw.size() - at);
    z.push_back(at + n == raw.size() ? 1 : 0);  // BFINAL on the last block, BTYPE 00 (stored)
    z.insert(z.end(), {uint8_t(n), uint8_t(n >> 8), uint8_t(~n), uint8_t(~n >> 8)});
    z.insert(z.end(), raw.begin() + ptrdiff_t(at), raw.begin() + ptrdiff_t(at + n));
    at += n;
  }
  uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (uint8_t v : raw) a = (a + v) % 65521u, b = (b + a) % 65521u;
  put32(z, b << 16 | a);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
}

// A 1, 2, 5 x 10^k step giving about `target` intervals over [lo, hi].
inline double nice_step(double lo, double hi, int target = 5) {
  const double raw = (hi - lo) / target, p = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

inline std::string tick_label(double v, double step) {
  char buf[32];
  if (std::abs(v) >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
  }
  const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

}  // namespace png_plot_detail

inline void write_line_plot_png(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& opt = {}) {
  using namespace png_plot_detail;
  if (opt.width < 200 || opt.height < 150 || opt.width > 8000 || opt.height > 8000)
    throw std::invalid_argument(path + ": plot size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) + " outside [200, 8000] x [150, 8000]");
  if (series.empty()) throw std::invalid_argument(path + ": nothing to plot");
  if (series.size() > palette().size() - kFirstSeries)
    throw std::invalid_argument(path + ": at most " + std::to_string(palette().size() - kFirstSeries) + " series");
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument(path + ": series '" + s.name + "' has different x and y counts");
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
  }
  if (!(x0 <= x1)) throw std::invalid_argument(path + ": no finite point to plot");
  if (y0 >= 0) y0 = 0;
  if (std::isfinite(opt.y_max) && opt.y_max > y0) y1 = std::min(y1, opt.y_max);
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  const double xs = nice_step(x0, x1), ys = nice_step(y0, y1);
  y1 = std::ceil(y1 / ys) * ys;
  Canvas c(opt.width, opt.height);
  const int left = 100, right = 20, top = opt.title.empty() && opt.y_label.empty() ? 20 : 50, bottom = opt.x_label.empty() ? 40 : 64;
  const int pw = opt.width - left - right, ph = opt.height - top - bottom;
  auto X = [&](double x) { return left + int(std::lround((x - x0) / (x1 - x0) * (pw - 1))); };
  auto Y = [&](double y) { return top + ph - 1 - int(std::lround((std::min(y, y1) - y0) / (y1 - y0) * (ph - 1))); };
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + ys * 1e-6; t += ys) {
    c.line(left, Y(t), left + pw - 1, Y(t), kGrey);
    const std::string l = tick_label(t, ys);
    c.text(left - 8 - text_width(l), Y(t) - 7, l, kBlack);
  }
  for (double t = std::ceil(x0 / xs) * xs; t <= x1 + xs * 1e-6; t += xs) {
    c.line(X(t), top + ph - 1, X(t), top + ph + 4, kBlack);
    const std::string l = tick_label(t, xs);
    c.text(X(t) - text_width(l) / 2, top + ph + 8, l, kBlack);
  }
  c.line(left, top, left, top + ph - 1, kBlack);
  c.line(left, top + ph - 1, left + pw - 1, top + ph - 1, kBlack);
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    bool have = false;
    int px = 0, py = 0;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have = false;
        continue;
      }
      const int qx = X(s.x[i]), qy = Y(s.y[i]);
      if (have) c.line(px, py, qx, qy, uint8_t(kFirstSeries + k), 2);
      px = qx, py = qy, have = true;
    }
  }
  int widest = 0;  // legend, top right inside the plot
  for (const PlotSeries& s : series) widest = std::max(widest, text_width(s.name));
  const int lx = left + pw - widest - 50, ly = top + 8;
  for (size_t k = 0; k < series.size(); ++k) {
    const int y = ly + int(k) * 20;
    c.line(lx, y + 6, lx + 24, y + 6, uint8_t(kFirstSeries + k), 3);
    c.text(lx + 32, y, series[k].name, kBlack);
  }
  if (!opt.title.empty()) c.text((opt.width - text_width(opt.title)) / 2, 12, opt.title, kBlack);
  if (!opt.x_label.empty()) c.text(left + (pw - text_width(opt.x_label)) / 2, opt.height - 24, opt.x_label, kBlack);
  if (!opt.y_label.empty()) c.text(8, top - 30, opt.y_label, kBlack);
  write_file_atomic(path, [&](std::ostream& out) { write_png(out, c); });
}

}  // namespace smf
