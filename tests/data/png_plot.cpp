#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "smf/data/formats/png_plot.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_png_plot_test {

using namespace smf;

namespace {

uint32_t be32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 | uint32_t(b[at + 2]) << 8 | uint32_t(b[at + 3]);
}

struct Decoded {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> palette, pixels;  // pixels: rows with their filter byte
};

// Checks the signature, every chunk's CRC, the zlib header, stored blocks and Adler-32.
Decoded decode(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  REQUIRE(b.size() > 8);
  CHECK(std::equal(sig, sig + 8, b.begin()));
  Decoded d;
  std::vector<uint8_t> z;
  bool end = false;
  for (size_t at = 8; at < b.size();) {
    const uint32_t n = be32(b, at);
    const std::string type(b.begin() + ptrdiff_t(at + 4), b.begin() + ptrdiff_t(at + 8));
    REQUIRE(at + 12 + n <= b.size());
    CHECK(crc32(b.data() + at + 4, n + 4) == be32(b, at + 8 + n));
    const std::vector<uint8_t> data(b.begin() + ptrdiff_t(at + 8), b.begin() + ptrdiff_t(at + 8 + n));
    if (type == "IHDR") {
      d.width = be32(data, 0), d.height = be32(data, 4);
      CHECK(data[8] == 8);  // bit depth
      CHECK(data[9] == 3);  // palette
    }
    if (type == "PLTE") d.palette = data;
    if (type == "IDAT") z.insert(z.end(), data.begin(), data.end());
    if (type == "IEND") end = true;
    at += 12 + n;
  }
  CHECK(end);
  REQUIRE(z.size() > 6);
  CHECK((z[0] * 256 + z[1]) % 31 == 0);  // zlib header check bits
  size_t at = 2;
  for (bool last = false; !last;) {
    last = z[at] & 1;
    CHECK((z[at] >> 1 & 3) == 0);  // stored
    const size_t n = z[at + 1] | z[at + 2] << 8, nn = z[at + 3] | z[at + 4] << 8;
    CHECK((n ^ nn) == 0xffff);
    d.pixels.insert(d.pixels.end(), z.begin() + ptrdiff_t(at + 5), z.begin() + ptrdiff_t(at + 5 + n));
    at += 5 + n;
  }
  uint32_t a = 1, s = 0;
  for (uint8_t v : d.pixels) a = (a + v) % 65521u, s = (s + a) % 65521u;
  CHECK(be32(z, at) == (s << 16 | a));
  return d;
}

}  // namespace

TEST_CASE("png_plot: a valid palette PNG with the series drawn in their colours") {
  const smf::test::TempDir scratch("png_plot", true);
  const std::string path = (scratch.path / "test.png").string();
  PlotSeries up{"up", {}, {}}, flat{"flat", {}, {}};
  for (int i = 0; i <= 100; ++i) up.x.push_back(i), up.y.push_back(0.5 * i), flat.x.push_back(i), flat.y.push_back(20);
  PlotOptions o;
  o.width = 400, o.height = 300, o.title = "Test plot", o.x_label = "frame", o.y_label = "L2-V (cm)";
  write_line_plot_png(path, {up, flat}, o);
  const Decoded d = decode(path);
  CHECK(d.width == 400);
  CHECK(d.height == 300);
  CHECK(d.palette.size() % 3 == 0);
  REQUIRE(d.pixels.size() == size_t(300) * 401);
  std::vector<int> count(256, 0);
  for (uint32_t y = 0; y < 300; ++y) {
    CHECK(d.pixels[size_t(y) * 401] == 0);  // filter type none
    for (uint32_t x = 0; x < 400; ++x) ++count[d.pixels[size_t(y) * 401 + 1 + x]];
  }
  CHECK(count[png_plot_detail::kWhite] > 400 * 300 / 2);
  CHECK(count[png_plot_detail::kBlack] > 0);
  CHECK(count[png_plot_detail::kFirstSeries] > 300);      // "up" spans the plot's width
  CHECK(count[png_plot_detail::kFirstSeries + 1] > 300);  // "flat" too
  CHECK(count[png_plot_detail::kFirstSeries + 2] == 0);
  CHECK_FALSE(smf::test::has_temporary(path));
}

TEST_CASE("png_plot: y_max clips, and bad input is refused naming the file") {
  const smf::test::TempDir scratch("png_plot_clip", true);
  const std::string path = (scratch.path / "clip.png").string();
  PlotSeries s{"huge", {0, 1, 2}, {1, 2, 1e300}};
  PlotOptions o;
  o.y_max = 5;
  write_line_plot_png(path, {s}, o);
  CHECK(decode(path).width == 960);
  std::filesystem::remove(path);
  CHECK_THROWS_WITH_AS(write_line_plot_png(path, {}, o), doctest::Contains("clip.png: nothing to plot"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(write_line_plot_png(path, {PlotSeries{"bad", {0, 1}, {1}}}, o), doctest::Contains("'bad'"), std::invalid_argument);
  CHECK_THROWS_AS(write_line_plot_png(path, {PlotSeries{"nan", {0}, {NAN}}}, o), std::invalid_argument);
  o.width = 10;
  CHECK_THROWS_AS(write_line_plot_png(path, {s}, o), std::invalid_argument);
  CHECK_FALSE(std::filesystem::exists(path));
}

}  // namespace data_png_plot_test
