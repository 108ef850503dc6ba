#pragma once
// A contact sheet of a mesh animation, to see at a glance whether a transfer moves the body:
// one column per chosen frame, the front view (seen from +Z: x to the right, y up) above the side
// view (seen from +X, the character's left: -z to the right), flat-shaded by a z-buffer
// software rasterizer, keypoints drawn as dots, the frame number under each column. Every view
// shares one scale and one floor line, so a body that slides or shrinks shows it. With per-vertex
// errors (PreviewOptions::vertex_errors) a column is coloured by them instead (8 levels from green,
// 0, to red, error_max and above; lit the same way), the heat map of evaluate --render; with per-face
// values (PreviewOptions::face_heat) each face so given is coloured by its own (annotate's check
// PNG: the keypoints' faces and the faces left out).
//   write_preview_png(path, F, frames, frame_numbers, keypoints, options)   written atomically
//   preview_canvas(...)  the same sheet as palette indices (preview_palette()), for tests
//   PreviewProjection(frames, options)(p, column, view)  where the sheet draws point p (to draw on it)
//     F          #F by 3 faces
//     frames     N poses (#V by 3 each, Y up)
//     keypoints  N matrices 22 by 3 (or empty: none drawn)
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/atomic_file.hpp"
#include "smf/data/formats/png_plot.hpp"

namespace smf {

struct PreviewOptions {
  int cell = 220;           // pixels per view (square)
  std::string title;        // written above the sheet
  std::vector<std::string> labels;  // under each column instead of "frame N" (empty: frame numbers)
  std::vector<Eigen::VectorXd> vertex_errors;  // per column #V errors, or empty (shaded); empty: none
  std::vector<Eigen::VectorXd> face_heat;      // per column #F values on the heat ramp (NaN: that face shaded), or empty; over vertex_errors
  double error_max = 1;     // the top of the heat ramp, in the errors' units
};

namespace preview_detail {
using namespace png_plot_detail;
constexpr int kShades = 200;       // palette entries 16 .. 16 + kShades - 1: the body's grey-blue ramp
constexpr uint8_t kShadeBase = 16, kDot = kFirstSeries + 3;  // dots in the plot palette's red
constexpr int kHeatLevels = 8, kHeatLights = 5;              // entries 216 .. 255: level x light
constexpr uint8_t kHeatBase = kShadeBase + kShades;
}  // namespace preview_detail

// The body's shades are palette entries kShadeBase and up.
inline std::vector<std::array<uint8_t, 3>> preview_palette() {
  std::vector<std::array<uint8_t, 3>> pal = png_plot_detail::palette();
  pal.resize(preview_detail::kShadeBase, {255, 255, 255});
  for (int s = 0; s < preview_detail::kShades; ++s) {
    const double t = 0.25 + 0.75 * s / (preview_detail::kShades - 1.0);
    pal.push_back({uint8_t(90 * t + 20), uint8_t(140 * t + 25), uint8_t(200 * t + 30)});
  }
  for (int h = 0; h < preview_detail::kHeatLevels; ++h)  // green -> yellow -> red
    for (int l = 0; l < preview_detail::kHeatLights; ++l) {
      const double t = h / (preview_detail::kHeatLevels - 1.0), lit = 0.55 + 0.45 * l / (preview_detail::kHeatLights - 1.0);
      const double r = t < 0.5 ? 2 * t : 1, g = t < 0.5 ? 1 : 2 * (1 - t);
      pal.push_back({uint8_t(lit * (40 + 215 * r)), uint8_t(lit * (40 + 180 * g)), uint8_t(lit * 40)});
    }
  return pal;
}

// Where the sheet draws: one scale for every view (the bounding box of all frames), a title band
// above the views; (x, y) the pixel of p in column `column`'s front (view 0) or side view (1), z its
// depth towards the viewer.
struct PreviewProjection {
  PreviewProjection(const std::vector<Eigen::MatrixXd>& frames, const PreviewOptions& opt)
      : cell(opt.cell), top(opt.title.empty() ? 8 : 30), lo(frames.at(0).colwise().minCoeff()), hi(frames[0].colwise().maxCoeff()) {
    for (const auto& X : frames) lo = lo.cwiseMin(X.colwise().minCoeff()), hi = hi.cwiseMax(X.colwise().maxCoeff());
    mid = 0.5 * (lo + hi);
    scale = 0.9 * cell / std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), 1e-9});
  }
  Eigen::Vector3d operator()(const Eigen::RowVector3d& p, int column, int view) const {
    const double u = view == 0 ? p.x() - mid.x() : -(p.z() - mid.z());
    return {column * cell + 0.5 * cell + scale * u, (top + view * cell) + 0.5 * cell - scale * (p.y() - mid.y()), view == 0 ? p.z() : p.x()};
  }
  int cell, top;
  Eigen::RowVector3d lo, hi, mid;
  double scale;
};

inline png_plot_detail::Canvas preview_canvas(const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                                              const std::vector<int64_t>& frame_numbers, const std::vector<Eigen::MatrixXd>& keypoints = {},
                                              const PreviewOptions& opt = {}) {
  using namespace png_plot_detail;
  if (frames.empty()) throw std::invalid_argument("write_preview_png: no frames to draw");
  if (frame_numbers.size() != frames.size() || (!keypoints.empty() && keypoints.size() != frames.size()))
    throw std::invalid_argument("write_preview_png: frames, frame numbers and keypoints differ in count");
  if ((!opt.labels.empty() && opt.labels.size() != frames.size()) || (!opt.vertex_errors.empty() && opt.vertex_errors.size() != frames.size()))
    throw std::invalid_argument("write_preview_png: labels or vertex errors differ in count from the frames");
  for (size_t i = 0; i < opt.vertex_errors.size(); ++i)
    if (opt.vertex_errors[i].size() && opt.vertex_errors[i].size() != frames[i].rows())
      throw std::invalid_argument("write_preview_png: column " + std::to_string(i) + " has " + std::to_string(opt.vertex_errors[i].size()) +
                                  " vertex errors for " + std::to_string(frames[i].rows()) + " vertices");
  if (!opt.face_heat.empty() && opt.face_heat.size() != frames.size())
    throw std::invalid_argument("write_preview_png: face heat differs in count from the frames");
  for (size_t i = 0; i < opt.face_heat.size(); ++i)
    if (opt.face_heat[i].size() && opt.face_heat[i].size() != F.rows())
      throw std::invalid_argument("write_preview_png: column " + std::to_string(i) + " has " + std::to_string(opt.face_heat[i].size()) +
                                  " face values for " + std::to_string(F.rows()) + " faces");
  if (!(opt.error_max > 0)) throw std::invalid_argument("write_preview_png: error_max must be positive");
  for (const auto& X : frames)
    if (X.cols() != 3 || (F.size() && F.maxCoeff() >= X.rows()) || !X.allFinite())
      throw std::invalid_argument("write_preview_png: a frame is not a finite #V by 3 pose of the faces");
  const PreviewProjection at(frames, opt);
  const int cell = opt.cell, top = at.top, label = 24;
  const int n = int(frames.size());
  Canvas c(n * cell, top + 2 * cell + label);
  if (!opt.title.empty()) c.text(8, 8, opt.title, kBlack, 2);
  std::vector<float> depth(size_t(c.w) * size_t(c.h));
  for (int i = 0; i < n; ++i) {
    for (int view = 0; view < 2; ++view) {
      const int ox = i * cell, oy = top + view * cell;
      auto project = [&](const Eigen::RowVector3d& p, double& sx, double& sy, double& d) {
        const Eigen::Vector3d q = at(p, i, view);
        sx = q.x(), sy = q.y(), d = q.z();
      };
      std::fill(depth.begin(), depth.end(), -std::numeric_limits<float>::infinity());
      const Eigen::MatrixXd& X = frames[size_t(i)];
      const Eigen::VectorXd* err = opt.vertex_errors.empty() || !opt.vertex_errors[size_t(i)].size() ? nullptr : &opt.vertex_errors[size_t(i)];
      const Eigen::VectorXd* heat = opt.face_heat.empty() || !opt.face_heat[size_t(i)].size() ? nullptr : &opt.face_heat[size_t(i)];
      for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::RowVector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), e = X.row(F(f, 2));
        const Eigen::Vector3d nrm = (b - a).cross(e - a).transpose();
        if (nrm.norm() == 0) continue;
        const Eigen::Vector3d to_viewer = view == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
        const double lit = std::abs(nrm.normalized().dot((to_viewer + Eigen::Vector3d(0.3, 0.5, 0.3)).normalized()));
        uint8_t colour = uint8_t(preview_detail::kShadeBase + std::min(preview_detail::kShades - 1, int(lit * preview_detail::kShades)));
        // the face's own value, else its mean vertex error, on the heat ramp
        const double value = heat ? (*heat)[f] : err ? ((*err)[F(f, 0)] + (*err)[F(f, 1)] + (*err)[F(f, 2)]) / 3 : std::nan("");
        if (!std::isnan(value)) {
          const int level = int(std::clamp(preview_detail::kHeatLevels * value / opt.error_max, 0.0, preview_detail::kHeatLevels - 1.0));
          const int light = std::min(preview_detail::kHeatLights - 1, int(lit * preview_detail::kHeatLights));
          colour = uint8_t(preview_detail::kHeatBase + level * preview_detail::kHeatLights + light);
        }
        double x[3], y[3], d[3];
        project(a, x[0], y[0], d[0]), project(b, x[1], y[1], d[1]), project(e, x[2], y[2], d[2]);
        const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        if (std::abs(area) < 1e-12) continue;
        const int x0 = std::max(ox, int(std::floor(std::min({x[0], x[1], x[2]})))), x1 = std::min(ox + cell - 1, int(std::ceil(std::max({x[0], x[1], x[2]}))));
        const int y0 = std::max(oy, int(std::floor(std::min({y[0], y[1], y[2]})))), y1 = std::min(oy + cell - 1, int(std::ceil(std::max({y[0], y[1], y[2]}))));
        for (int py = y0; py <= y1; ++py)
          for (int px = x0; px <= x1; ++px) {
            const double qx = px + 0.5, qy = py + 0.5;
            const double w0 = ((x[1] - qx) * (y[2] - qy) - (x[2] - qx) * (y[1] - qy)) / area;
            const double w1 = ((x[2] - qx) * (y[0] - qy) - (x[0] - qx) * (y[2] - qy)) / area;
            const double w2 = 1 - w0 - w1;
            if (w0 < 0 || w1 < 0 || w2 < 0) continue;
            const float z = float(w0 * d[0] + w1 * d[1] + w2 * d[2]);
            float& zb = depth[size_t(py) * size_t(c.w) + size_t(px)];
            if (z > zb) zb = z, c.set(px, py, colour);
          }
      }
      // The floor (the lowest point over all frames) and the keypoints.
      double fx, fy, fd;
      project(Eigen::RowVector3d(at.mid.x(), at.lo.y(), at.mid.z()), fx, fy, fd);
      c.line(ox + 4, int(fy), ox + cell - 5, int(fy), kGrey);
      if (!keypoints.empty())
        for (Eigen::Index k = 0; k < keypoints[size_t(i)].rows(); ++k) {
          double kx, ky, kd;
          project(keypoints[size_t(i)].row(k), kx, ky, kd);
          for (int a = -2; a <= 2; ++a)
            for (int b = -2; b <= 2; ++b)
              if (a * a + b * b <= 5) c.set(int(kx) + a, int(ky) + b, preview_detail::kDot);
        }
    }
    std::string num = opt.labels.empty() ? "frame " + std::to_string(frame_numbers[size_t(i)]) : opt.labels[size_t(i)];
    const int size = text_width(num, 2) <= cell - 4 ? 2 : 1;  // long labels in the small font, cut to the column
    while (text_width(num, size) > cell - 4) num.pop_back();
    c.text(i * cell + (cell - text_width(num, size)) / 2, top + 2 * cell + 4, num, kBlack, size);
    if (i > 0) c.line(i * cell, top, i * cell, top + 2 * cell, kGrey);
  }
  return c;
}

inline void write_preview_png(const std::string& path, const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                              const std::vector<int64_t>& frame_numbers, const std::vector<Eigen::MatrixXd>& keypoints = {},
                              const PreviewOptions& opt = {}) {
  const png_plot_detail::Canvas c = preview_canvas(F, frames, frame_numbers, keypoints, opt);
  write_file_atomic(path, [&](std::ostream& out) { png_plot_detail::write_png(out, c, preview_palette()); });
}

}  // namespace smf
