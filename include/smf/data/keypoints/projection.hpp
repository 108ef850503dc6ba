#pragma once
// 2D keypoints from 3D ones: orthographic and pinhole projection of a keypoint sequence
// (keypoints.hpp layout: T by K*3 in, T by K*2 out).
//
// Orthographic (the model's 2D mode): u = s (R x)_x + o_x, v = s (R x)_y + o_y. The default camera
// (R = I) looks at the character's front from +Z, so 2D = (x, y), Y up, depth = z.
// Pinhole: c = R x + t in a camera frame looking down +z; u = fx c_x / c_z + cx, v = fy c_y / c_z + cy.
// look_at() builds R, t with image v pointing down (pixel convention, as pose estimators write).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace smf {

struct OrthographicCamera {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world to camera
  double scale = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

struct PinholeCamera {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world to camera
  Eigen::Vector3d translation = Eigen::Vector3d(0, 0, 3);
  double fx = 1000, fy = 1000, cx = 500, cy = 500;           // pixels
};

namespace projection_detail {
inline void check_layout(const Eigen::MatrixXd& S, const char* who) {
  if (S.cols() % 3 != 0)
    throw std::invalid_argument(std::string(who) + ": expected T by K*3 keypoints, got " + std::to_string(S.cols()) + " columns");
}
}  // namespace projection_detail

// S  T by K*3 (or any N by 3*M of points); returns T by K*2
inline Eigen::MatrixXd project_orthographic(const Eigen::MatrixXd& S, const OrthographicCamera& cam = {}) {
  projection_detail::check_layout(S, "project_orthographic");
  const Eigen::Index K = S.cols() / 3;
  Eigen::MatrixXd out(S.rows(), 2 * K);
  for (Eigen::Index t = 0; t < S.rows(); ++t)
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::Vector3d c = cam.rotation * S.block<1, 3>(t, 3 * k).transpose();
      out.block<1, 2>(t, 2 * k) = (cam.scale * c.head<2>() + cam.offset).transpose();
    }
  return out;
}

// Throws std::invalid_argument naming frame and keypoint if one lies at or behind the camera.
inline Eigen::MatrixXd project_pinhole(const Eigen::MatrixXd& S, const PinholeCamera& cam) {
  projection_detail::check_layout(S, "project_pinhole");
  const Eigen::Index K = S.cols() / 3;
  Eigen::MatrixXd out(S.rows(), 2 * K);
  for (Eigen::Index t = 0; t < S.rows(); ++t)
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::Vector3d c = cam.rotation * S.block<1, 3>(t, 3 * k).transpose() + cam.translation;
      if (!(c.z() > 1e-9))
        throw std::invalid_argument("project_pinhole: frame " + std::to_string(t) + " keypoint " + std::to_string(k) +
                                    " is at or behind the camera (depth " + std::to_string(c.z()) + ")");
      out(t, 2 * k) = cam.fx * c.x() / c.z() + cam.cx;
      out(t, 2 * k + 1) = cam.fy * c.y() / c.z() + cam.cy;
    }
  return out;
}

// A camera at `eye` looking at `target`: camera z toward the target, camera y = image down
// (opposite `up`), x = image right.
inline void look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                    PinholeCamera& cam) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = (-up).cross(z).normalized();
  if (!x.allFinite() || x.norm() < 0.5) throw std::invalid_argument("look_at: view direction parallel to up");
  const Eigen::Vector3d y = z.cross(x);
  cam.rotation.row(0) = x.transpose();
  cam.rotation.row(1) = y.transpose();
  cam.rotation.row(2) = z.transpose();
  cam.translation = -cam.rotation * eye;
}

// Pixel coordinates (x right, y down) to the model's 2D frame (x right, y up, metres).
// S  T by K*2 pixels; returns T by K*2
inline Eigen::MatrixXd pixels_to_plane(const Eigen::MatrixXd& S, double metres_per_pixel) {
  if (S.cols() % 2 != 0) throw std::invalid_argument("pixels_to_plane: expected T by K*2 keypoints");
  if (!(metres_per_pixel > 0)) throw std::invalid_argument("pixels_to_plane: metres_per_pixel must be > 0");
  Eigen::MatrixXd out = S * metres_per_pixel;
  for (Eigen::Index c = 1; c < S.cols(); c += 2) out.col(c) *= -1.0;
  return out;
}

}  // namespace smf
