#pragma once
// transfer_annotation(source V, F, annotation, target V, F) -> the keypoint annotation of a target
// mesh of the same kind as an annotated source (human to human, quadruped to quadruped), across
// builds, tessellations, genus and detached parts, with a confidence per keypoint. A target the
// source cannot be fitted to is refused with AnnotationTransferRefused, naming the keypoint.
//
// How (both meshes Y up, each scaled to 1.7 m tall with its soles at y = 0, centred in x and z;
// distances below are at that scale):
//  1. Heading. The source is turned about Y onto the target: the principal axes of the two
//     horizontal footprints (area-weighted face centroids) give four candidate turns (the major
//     axes matched either way, or crossed); each is tried with a stiff fit (step 2 at 40 and
//     20 cm only) and the one that fits best is kept. A human's front and back fit about equally
//     well (4-8% apart), so among the turns within 15% of the best, one that points the source's
//     front away from the target's is not taken: each mesh's front, along its footprint's minor
//     axis, is where its feet reach further out from the shins (toes against heels). This decides left/right and front/back once,
//     globally, so a left keypoint cannot land on the right limb.
//  1b. Limbs. Where the source stands upright and auto_annotate_humanoid reads the target as a
//     humanoid, each source limb bone (thigh, shin, foot, upper arm, forearm) more than 20 degrees
//     from the target's is turned onto its direction (keypoint skinning of the source), so a
//     T-pose source meets a target whose arms hang, and steps 2 and 3 start from it.
//     The target is then read by the faces --auto reads (no long hair behind the legs).
//  2. Surface. The source's vertices are moved onto the target by non-rigid ICP: each pass pairs
//     source vertices with their nearest target points and target points (vertices and face
//     centroids) with their nearest source vertex, only where the normals agree and within
//     max(2 s, 5 cm), and solves (W + s^2 L) d = W (r - x0) for the displacement d from the turned
//     source x0 (W: the pairs' areas, r: their mean target point, L: the source's cotangent
//     Laplacian), with a smoothing length s from 40 cm down to 1.5 cm, two passes each:
//     coarse-to-fine, independent of either tessellation, and blind to connectivity (genus,
//     detached parts).
//  3. Faces. Each target face takes the deformed source face nearest to it (normals agreeing):
//     keypoint k gets the target faces that land in the source's faces of k, i.e. the source's
//     ring (or patch) of faces carried over with the target's own tessellation; when none lands
//     there, the target face nearest to where the source's keypoint lands.
//  4. Joints. Where the source stands upright and auto_annotate_humanoid reads both meshes, a
//     keypoint whose source faces are a ball of the depth-radius rule (depth_radii; the generated
//     characters', --auto's and --from's own annotations) is placed by its joint instead of its
//     faces' shape: the source's joint read back from its faces (joint_from_faces, about --auto's
//     joint on the source), its offset from --auto's joint carried onto --auto's joint on the
//     target (in each body's frame, turned as a limb's bone turns) and the target's faces taken by
//     the same rule. An offset under joint_noise (2 cm) is taken for the readings' noise and dropped; a
//     larger one is the source's convention (hip joints set low, say) and kept. A trunk keypoint's
//     faces are a large patch that follows the build, which carried faces do not.
// Confidence per keypoint (0..1), the weakest of: the fit of the source's surface around it (its
// faces and those within 10 cm: mean point-to-plane distance to the target, 0 at 8 cm), its
// stretch (area ratio, 0 at 32x either way), the agreement of the target faces' keypoint with
// where the source's lands (0 at 25 cm; placed by its joint, --auto's confidence in the target's
// joint instead), and the source's skeleton kept (0 when a left keypoint
// lands right of its right twin, or its bone from its parent turns back by more than 120 degrees
// or, a limb's (thigh, shin, upper arm, forearm), changes length more than twofold).
// Both meshes are read by their body alone (body_faces: the largest component and the parts that
// touch it), so that detached parts (a hat, glasses, wings) change neither the scale nor the fit,
// and get no keypoint.
// Not handled: a quadruped (or any target --auto refuses) in a pose far from the source's: the
// stiff stages cannot turn a limb, and that limb's keypoints are refused (low fit).
// Cost: O(#Vs (#Vt + #Ft)) per pass (brute-force nearest points), 34 passes: about 2 s for two
// 2000-face meshes on one core, with --auto's reading of both and step 4's search for the source's
// joints 2.9 s for 2000 -> 3000 faces (step 4 adds 0.2 s).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/body_faces.hpp"
#include "smf/data/keypoints/joint_from_faces.hpp"
#include "smf/data/keypoints/keypoint_skinning.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/geom/cotangent_laplacian.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/geom/face_normals.hpp"

namespace smf {

// Thrown when the target cannot be matched to the source; `keypoint` is the one that failed.
struct AnnotationTransferRefused : std::runtime_error {
  int keypoint;
  AnnotationTransferRefused(int k, const std::string& why)
      : std::runtime_error("cannot propagate the annotation: keypoint '" + keypoint_names()[size_t(k)] + "': " + why), keypoint(k) {}
};

struct AnnotationTransferOptions {
  double min_confidence = 0.5;      // refuse when a keypoint's confidence is below this
  bool pose_limbs = true;           // an upright source and a target auto_annotate_humanoid reads: the
                                    // source's limbs turned onto the target's first (step 1b)
  bool carry_joints = true;         // ... and a source it reads: keypoints placed by their joints (step 4)
  double joint_noise = 0.02;        // step 4: a source joint's offset from --auto's under this is the readings'
                                    // noise and dropped (m at 1.7 m; eval/probes/from_joints.cpp)
  std::string source_name = "source", target_name = "target";  // named in error messages
};

struct AnnotationTransfer {
  KeypointAnnotation annotation;                   // the target's keypoint faces
  std::array<double, kNumKeypoints> confidence{};  // 0..1 per keypoint
  Eigen::MatrixXd keypoints;                       // 22 by 3: where the source's keypoints land, target coordinates
  Eigen::MatrixXd deformed_source;                 // #Vs by 3: the source fitted onto the target, target coordinates
  double heading_degrees = 0;                      // the turn about Y taking the source onto the target
  double limbs_turned_degrees = 0;                 // the largest turn of a source limb bone in step 1b (0: not posed)
  std::string limbs_not_read;                      // why auto_annotate_humanoid did not read the target for step 1b,
                                                   // the source standing upright ("": it did, or step 1b was not tried)
  std::string joints_not_read;                     // why it did not read the source for step 4 ("": it did, or not tried)
  std::array<bool, kNumKeypoints> by_joint{};      // placed by its carried joint (step 4), not by its carried faces
  double fit_cm = 0;                               // mean distance between the fitted surfaces (cm at 1.7 m)
};

namespace annotation_transfer_detail {

constexpr double kHeight = 1.7;  // the working frame's height (m)
constexpr double kFar = 1e6;     // added to a squared distance where normals disagree

inline double clamp01(double x) { return std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0); }

// A mesh in the working frame: 1.7 m tall, soles at y = 0, centred in x and z (the extent of its
// body, body_faces: a hat or glasses floating apart, wings and capes do not count).
struct Working {
  Eigen::MatrixXd U;                 // #V by 3
  Eigen::RowVector3d origin;         // U = (V - origin) * scale
  double scale = 1;
  Eigen::MatrixXi F;                 // the body's faces of non-zero area (indices into U)
  std::vector<int> faces;            // the input face of each row of F
  Eigen::VectorXd area;              // their areas
  std::vector<char> main;            // per input face: one of the body's (body_faces)
};

inline void validate_body_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::string& name) {
  const Eigen::Index nv = V.rows();
  if (V.cols() != 3 || F.cols() != 3) throw std::invalid_argument(name + ": vertices and faces must have 3 columns");
  if (F.rows() < 20) throw std::invalid_argument(name + ": " + std::to_string(F.rows()) + " faces; too few for a body");
  if (F.minCoeff() < 0 || F.maxCoeff() >= nv) throw std::invalid_argument(name + ": a face index is outside [0, " + std::to_string(nv) + ")");
  if (!V.allFinite()) throw std::invalid_argument(name + ": a vertex coordinate is not finite");
}

// V, F  a mesh validate_body_mesh accepts
// body  the faces read as the body (body_faces, or those auto_annotate_humanoid read)
inline Working working_frame(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& body, const std::string& name) {
  // the body's extent (a hat or glasses floating apart, wings, do not set the height)
  Working w;
  w.main.assign(size_t(F.rows()), 0);
  for (int f : body) w.main[size_t(f)] = 1;
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (w.main[size_t(f)])
      for (int c = 0; c < 3; ++c) lo = lo.cwiseMin(V.row(F(f, c))), hi = hi.cwiseMax(V.row(F(f, c)));
  if (!(hi.y() - lo.y() > 0)) throw std::invalid_argument(name + ": the mesh is flat along Y (Y must be up)");
  w.scale = kHeight / (hi.y() - lo.y());
  w.origin << 0.5 * (lo.x() + hi.x()), lo.y(), 0.5 * (lo.z() + hi.z());
  w.U = (V.rowwise() - w.origin) * w.scale;
  const Eigen::MatrixXd AV = face_area_vectors(w.U, F);
  std::vector<int> keep;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (0.5 * AV.row(f).norm() > 1e-12 && w.main[size_t(f)]) keep.push_back(int(f));
  if (keep.size() < 20) throw std::invalid_argument(name + ": fewer than 20 faces of non-zero area");
  w.F.resize(Eigen::Index(keep.size()), 3);
  w.area.resize(Eigen::Index(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i) w.F.row(Eigen::Index(i)) = F.row(keep[i]), w.area[Eigen::Index(i)] = 0.5 * AV.row(keep[i]).norm();
  w.faces = keep;
  return w;
}

// Unit normals of faces (zero for a zero-area face) and of vertices (area-weighted; zero, not
// geom's +Y, where there is no area: a zero normal agrees with every other in `nearest`).
inline Eigen::MatrixXd unit_rows(Eigen::MatrixXd N) {
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double n = N.row(i).norm();
    N.row(i) = n > 0 ? Eigen::RowVector3d(N.row(i) / n) : Eigen::RowVector3d::Zero();
  }
  return N;
}
inline Eigen::MatrixXd vertex_normals_of(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F) {
  const Eigen::MatrixXd AV = face_area_vectors(X, F);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(X.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) N.row(F(f, c)) += AV.row(f);
  return unit_rows(N);
}

// For each row of A, the nearest row of B whose normal agrees (NA . NB >= min_dot; zero normals
// agree with all); brute force (O(#A #B)).
struct Nearest {
  Eigen::VectorXi index;  // #A
  Eigen::VectorXd dist2;  // #A squared distances (kFar added where no normal agrees)
};
inline Nearest nearest(const Eigen::MatrixXd& A, const Eigen::MatrixXd& NA, const Eigen::MatrixXd& B, const Eigen::MatrixXd& NB,
                       double min_dot = 0.2) {
  Nearest out;
  out.index.resize(A.rows());
  out.dist2.resize(A.rows());
  // B's points and normals interleaved, 6 doubles each
  std::vector<double> b(size_t(B.rows()) * 6);
  for (Eigen::Index j = 0; j < B.rows(); ++j)
    for (int c = 0; c < 3; ++c) b[size_t(6 * j + c)] = B(j, c), b[size_t(6 * j + 3 + c)] = NB(j, c);
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const double x = A(i, 0), y = A(i, 1), z = A(i, 2), nx = NA(i, 0), ny = NA(i, 1), nz = NA(i, 2);
    double best = std::numeric_limits<double>::infinity();
    int arg = 0;
    for (size_t j = 0, n = size_t(B.rows()); j < n; ++j) {
      const double* p = &b[6 * j];
      const double dx = p[0] - x, dy = p[1] - y, dz = p[2] - z, c = p[3] * nx + p[4] * ny + p[5] * nz;
      const double e = dx * dx + dy * dy + dz * dz + (c < min_dot && c != 0.0 ? kFar : 0.0);
      if (e < best) best = e, arg = int(j);
    }
    out.dist2[i] = best;
    out.index[i] = arg;
  }
  return out;
}

// The target as points for fitting: its face centroids and vertices, with normals and areas.
struct Samples {
  Eigen::MatrixXd P, N;  // #S by 3
  Eigen::VectorXd a;     // #S
};
inline Samples samples_of(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F, const Eigen::VectorXd& area) {
  std::vector<char> used(size_t(X.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) used[size_t(F(f, c))] = 1;
  std::vector<int> verts;
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    if (used[size_t(v)]) verts.push_back(int(v));
  const Eigen::Index nf = F.rows(), n = nf + Eigen::Index(verts.size());
  Samples s;
  s.P.resize(n, 3), s.N.resize(n, 3), s.a.resize(n);
  s.P.topRows(nf) = face_centroids(X, F);
  s.N.topRows(nf) = unit_rows(face_area_vectors(X, F));
  s.a.head(nf) = 0.5 * area;
  const Eigen::MatrixXd VN = vertex_normals_of(X, F);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(X.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) M[F(f, c)] += area[f] / 3.0;
  for (size_t i = 0; i < verts.size(); ++i) {
    const Eigen::Index r = nf + Eigen::Index(i);
    s.P.row(r) = X.row(verts[i]), s.N.row(r) = VN.row(verts[i]), s.a[r] = 0.5 * M[verts[i]];
  }
  return s;
}

// Two-sided mean distance (area-weighted) between the source vertices X (masses M) and the samples.
inline double fit_distance(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F, const Eigen::VectorXd& M, const Samples& T) {
  const Eigen::MatrixXd NX = vertex_normals_of(X, F);
  const Nearest fw = nearest(X, NX, T.P, T.N), bw = nearest(T.P, T.N, X, NX);
  const double a = (fw.dist2.cwiseMin(0.04).cwiseSqrt().cwiseProduct(M)).sum() / M.sum();
  const double b = (bw.dist2.cwiseMin(0.04).cwiseSqrt().cwiseProduct(T.a)).sum() / T.a.sum();
  return 0.5 * (a + b);
}

// Non-rigid ICP of the source (vertices X0, faces F, cotangent Laplacian L, masses M) onto the samples T,
// through the smoothing lengths `lengths` (m), `passes` pairings each. Returns the fitted vertices.
inline Eigen::MatrixXd fit_surface(const Eigen::MatrixXd& X0, const Eigen::MatrixXi& F, const Eigen::SparseMatrix<double>& L,
                                   const Eigen::VectorXd& M, const Samples& T, const std::vector<double>& lengths, int passes) {
  const Eigen::Index n = X0.rows();
  Eigen::MatrixXd X = X0;
  for (double s : lengths)
    for (int pass = 0; pass < passes; ++pass) {
      const Eigen::MatrixXd NX = vertex_normals_of(X, F);
      const Nearest fw = nearest(X, NX, T.P, T.N), bw = nearest(T.P, T.N, X, NX);
      // pairs farther than a few smoothing lengths (or with no agreeing normal) are left out
      const double cut2 = std::pow(std::max(2.0 * s, 0.05), 2);
      Eigen::VectorXd W = Eigen::VectorXd::Zero(n);
      Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, 3);
      for (Eigen::Index i = 0; i < n; ++i)
        if (fw.dist2[i] < cut2 && M[i] > 0) W[i] += M[i], R.row(i) += M[i] * T.P.row(fw.index[i]);
      for (Eigen::Index j = 0; j < T.P.rows(); ++j)
        if (bw.dist2[j] < cut2) W[bw.index[j]] += T.a[j], R.row(bw.index[j]) += T.a[j] * T.P.row(j);
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
      for (Eigen::Index i = 0; i < n; ++i)
        if (W[i] > 0) rhs.row(i) = R.row(i) - W[i] * X0.row(i);  // W (r - x0), r the weighted mean target
      Eigen::SparseMatrix<double> A = s * s * L;
      Eigen::VectorXd diag = W + 1e-4 * M + Eigen::VectorXd::Constant(n, 1e-12);
      A += Eigen::SparseMatrix<double>(diag.asDiagonal());
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
      if (ldlt.info() != Eigen::Success) throw std::runtime_error("transfer_annotation: the fitting system could not be factorized");
      X = X0 + ldlt.solve(rhs);
    }
  return X;
}

// How much further the feet reach out from the shins along +u than along -u (u horizontal, unit):
// the faces below 12 cm against the centroid of those at 14-20 cm. Positive on a human when u
// is its front (toes against heels).
inline double toes_along(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F, const Eigen::VectorXd& area, const Eigen::RowVector3d& u) {
  const Eigen::MatrixXd C = face_centroids(X, F);
  double hi = -std::numeric_limits<double>::infinity(), lo = -hi, shin = 0, w = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double y = C(f, 1), p = C.row(f).dot(u);
    if (y < 0.12) hi = std::max(hi, p), lo = std::min(lo, p);
    if (y > 0.14 && y < 0.2) shin += area[f] * p, w += area[f];
  }
  return std::isfinite(hi) && w > 0 ? hi + lo - 2 * shin / w : 0.0;
}

// The rotation about Y by `rad`.
inline Eigen::Matrix3d turn(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

// The turn about Y (turn(angle) takes +X onto it) of the footprint's major axis: the direction of
// largest area-weighted spread of the face centroids in the (x, z) plane.
inline double major_axis_angle(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F, const Eigen::VectorXd& area) {
  const Eigen::MatrixXd C = face_centroids(X, F);
  const double w = area.sum();
  const double mx = C.col(0).dot(area) / w, mz = C.col(2).dot(area) / w;
  double sxx = 0, szz = 0, sxz = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double x = C(f, 0) - mx, z = C(f, 2) - mz;
    sxx += area[f] * x * x, szz += area[f] * z * z, sxz += area[f] * x * z;
  }
  // direction (cos t, sin t) in (x, z) maximising the spread
  const double t = 0.5 * std::atan2(2 * sxz, sxx - szz);
  return -t;  // turn(a) takes +X to (cos a, 0, -sin a)
}

// Whether a bone from joint p (SMPL order) is a limb's: a thigh, shin, upper arm or forearm (from a
// hip, knee, shoulder or elbow), or with_feet a foot (from an ankle).
inline bool limb_bone_from(int p, bool with_feet) {
  return p == 1 || p == 2 || p == 4 || p == 5 || p == 16 || p == 17 || p == 18 || p == 19 || (with_feet && (p == 7 || p == 8));
}

// Whether a body's keypoints stand upright: pelvis to neck within 30 degrees of +Y (a human's;
// a quadruped's spine lies along the ground).
inline bool upright(const Eigen::MatrixXd& K) {
  const Eigen::RowVector3d spine = K.row(12) - K.row(0);
  return spine.norm() > 0 && spine.y() > std::cos(M_PI / 6) * spine.norm();
}

// The source's keypoints K (22 by 3, working frame) with each limb bone (thigh, shin, foot, upper
// arm, forearm: from a hip, knee, ankle, shoulder or elbow) that lies more than kLimbTurn degrees
// from the target's (Kt) turned onto its direction, its length kept; the rest of the tree moves
// with its parent. turned: the largest turn (degrees; 0 where none turned).
constexpr double kLimbTurn = 20;
inline Eigen::MatrixXd limbs_turned_onto(const Eigen::MatrixXd& K, const Eigen::MatrixXd& Kt, double& turned) {
  const auto& parents = keypoint_parents();
  Eigen::MatrixXd G = K;
  turned = 0;
  for (int k = 1; k < kNumKeypoints; ++k) {  // parents precede children in SMPL order
    const int p = parents[size_t(k)];
    const Eigen::RowVector3d bone = K.row(k) - K.row(p), target = Kt.row(k) - Kt.row(p);
    const double angle = bone.norm() > 1e-9 && target.norm() > 1e-9
                             ? std::acos(std::clamp(bone.normalized().dot(target.normalized()), -1.0, 1.0)) * 180 / M_PI : 0;
    const bool turn = limb_bone_from(p, true) && angle > kLimbTurn;
    G.row(k) = G.row(p) + (turn ? Eigen::RowVector3d(bone.norm() * target.normalized()) : bone);
    if (turn) turned = std::max(turned, angle);
  }
  return G;
}

// A humanoid's frame as --auto reads it (columns: left, up, front), from its left direction.
inline Eigen::Matrix3d body_frame(const Eigen::Vector3d& left) {
  const Eigen::Vector3d x = Eigen::Vector3d(left.x(), 0, left.z()).normalized(), y = Eigen::Vector3d::UnitY();
  Eigen::Matrix3d R;
  R << x, y, x.cross(y);
  return R;
}

// #V flags: the vertices of the faces F.
inline std::vector<char> vertices_of(const Eigen::MatrixXi& F, Eigen::Index num_vertices) {
  std::vector<char> used(size_t(num_vertices), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) used[size_t(F(f, c))] = 1;
  return used;
}

// Step 4 (see the top): the target's faces of each keypoint the source's faces take by the
// depth-radius rule, placed by the source's joint carried onto the target's --auto joint.
// S, T  the working frames; source: the source's annotation
// Js, Jt  22 by 3 --auto's joints of the source and of the target (working frames)
// Rs, Rt  their body frames
// out   the target's faces, replaced where by_joint becomes true
// noise   offsets from --auto's joint under this are dropped
inline void place_by_joints(const Working& S, const Eigen::MatrixXi& Fs, const KeypointAnnotation& source, const Working& T,
                            const Eigen::MatrixXd& Js, const Eigen::MatrixXd& Jt, const Eigen::Matrix3d& Rs, const Eigen::Matrix3d& Rt,
                            double noise, KeypointAnnotation& out, std::array<bool, kNumKeypoints>& by_joint) {
  const std::vector<char> used_s = vertices_of(S.F, S.U.rows()), used_t = vertices_of(T.F, T.U.rows());
  const auto& parents = keypoint_parents();
  Eigen::MatrixXd G = Jt;  // the target's joints
  for (int k = 0; k < kNumKeypoints; ++k) {
    const JointFromFaces j = joint_from_faces(S.U, Fs, source.faces[size_t(k)], Js.row(k), kHeight, used_s);
    if (j.jaccard < kRuleJaccard) continue;
    Eigen::Vector3d offset = Rs.transpose() * (j.joint - Js.row(k)).transpose();  // the source's body frame
    const int p = parents[size_t(k)];
    if (p >= 0 && limb_bone_from(p, true)) {  // turned as the limb's bone turns from source to target
      const Eigen::Vector3d bs = Rs.transpose() * (Js.row(k) - Js.row(p)).transpose(), bt = Rt.transpose() * (Jt.row(k) - Jt.row(p)).transpose();
      if (bs.norm() > 1e-9 && bt.norm() > 1e-9) offset = Eigen::Quaterniond::FromTwoVectors(bs, bt) * offset;
    }
    if (offset.norm() >= noise) G.row(k) += (Rt * offset).transpose();
    by_joint[size_t(k)] = true;
  }
  const KeypointAnnotation rule = annotation_from_joints(T.U, T.F, G, depth_radii(T.U, G, kDepthRadiusScale, 1e-6 * kHeight, used_t));
  for (int k = 0; k < kNumKeypoints; ++k)
    if (by_joint[size_t(k)]) {
      out.faces[size_t(k)].clear();
      for (int f : rule.faces[size_t(k)]) out.faces[size_t(k)].push_back(T.faces[size_t(f)]);
      std::sort(out.faces[size_t(k)].begin(), out.faces[size_t(k)].end());
    }
}

}  // namespace annotation_transfer_detail

// Vs, Fs   source vertices (#Vs by 3, Y up) and faces (#Fs by 3)
// source   its annotation (face indices into Fs)
// Vt, Ft   target vertices (#Vt by 3, Y up) and faces (#Ft by 3)
inline AnnotationTransfer transfer_annotation(const Eigen::MatrixXd& Vs, const Eigen::MatrixXi& Fs, const KeypointAnnotation& source,
                                              const Eigen::MatrixXd& Vt, const Eigen::MatrixXi& Ft,
                                              const AnnotationTransferOptions& opt = {}) {
  using namespace annotation_transfer_detail;
  validate_body_mesh(Vs, Fs, opt.source_name), validate_body_mesh(Vt, Ft, opt.target_name);
  if (!(opt.joint_noise >= 0) || !std::isfinite(opt.joint_noise))
    throw std::invalid_argument("transfer_annotation: joint_noise must be a finite distance >= 0, got " + std::to_string(opt.joint_noise));
  const Working S = working_frame(Vs, Fs, body_faces(Vs, Fs), opt.source_name);
  validate_keypoint_annotation(source, int(Fs.rows()), opt.source_name + "'s annotation");
  // the source's keypoints, working frame
  const Eigen::MatrixXd Ks = keypoint_positions(S.U, Fs, source);
  // a humanoid target auto_annotate_humanoid reads (the source upright too): its keypoints turn
  // the source's limbs in step 1b, and the faces it reads are the target's body (no long hair)
  std::vector<int> target_body;  // ascending
  Eigen::MatrixXd Kt_auto;       // 22 by 3, target mesh coordinates
  AutoAnnotation At, As;         // --auto's readings of the target and (step 4) of the source
  std::string limbs_not_read, joints_not_read;
  if ((opt.pose_limbs || opt.carry_joints) && upright(Ks)) try {
      At = auto_annotate_humanoid(Vt, Ft);
      const AutoAnnotation& a = At;
      Kt_auto = keypoint_positions(Vt, Ft, a.annotation);
      for (int f = 0, i = 0; f < int(Ft.rows()); ++f)  // every face but the (ascending) left out
        if (i < int(a.left_out.size()) && a.left_out[size_t(i)] == f) ++i;
        else target_body.push_back(f);
    } catch (const AutoAnnotationRefused& e) {  // not read as a humanoid: no step 1b
      limbs_not_read = e.what();
    } catch (const std::invalid_argument& e) {  // (a flat mesh, say: working_frame names it below)
      limbs_not_read = e.what();
    }
  if (Kt_auto.size() == 0) target_body = body_faces(Vt, Ft);
  if (opt.carry_joints && Kt_auto.size()) try {
      As = auto_annotate_humanoid(Vs, Fs);
    } catch (const AutoAnnotationRefused& e) {  // the source not read: its faces carried as they land
      joints_not_read = e.what();
    } catch (const std::invalid_argument& e) {
      joints_not_read = e.what();
    }
  const Working T = working_frame(Vt, Ft, target_body, opt.target_name);
  if (Kt_auto.size()) Kt_auto = (Kt_auto.rowwise() - T.origin) * T.scale;
  const Samples TS = samples_of(T.U, T.F, T.area);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(S.U, S.F);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(S.U.rows());
  for (Eigen::Index f = 0; f < S.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) M[S.F(f, c)] += S.area[f] / 3.0;

  // --- 1. heading: four turns of the source, each fitted stiffly; the best kept.
  const double a_s = major_axis_angle(S.U, S.F, S.area), a_t = major_axis_angle(T.U, T.F, T.area);
  const Eigen::RowVector3d cs = (face_centroids(S.U, S.F).transpose() * S.area / S.area.sum()).transpose();
  const Eigen::RowVector3d ct = (face_centroids(T.U, T.F).transpose() * T.area / T.area.sum()).transpose();
  // source points P turned by `rad` about Y onto the target (centroid on centroid, soles on the floor)
  auto place = [&](const Eigen::MatrixXd& P, double rad) {
    Eigen::MatrixXd X = ((P.rowwise() - cs) * turn(rad).transpose()).rowwise() + ct;
    X.col(1) = P.col(1);
    return X;
  };
  // among turns that fit within 15% of the best, one pointing the source's front away from the
  // target's is not taken (a human's front and back fit about equally well, 4-8% apart, a
  // quadruped's head and tail 25%; the toes tell a human's apart): the front of each mesh along
  // its footprint's minor axis, where the toes tell (|reach| > 3 cm: generated humans 5-16 cm;
  // 1.4 cm on one whose feet decimation wore to points, before it kept them)
  auto front = [](const Working& W, double a) {
    const Eigen::RowVector3d minor = (turn(a + 0.5 * M_PI) * Eigen::Vector3d::UnitX()).transpose();
    const double t = toes_along(W.U, W.F, W.area, minor);
    return std::abs(t) > 0.03 ? Eigen::RowVector3d(t > 0 ? minor : -minor) : Eigen::RowVector3d::Zero();
  };
  const Eigen::RowVector3d front_s = front(S, a_s), front_t = front(T, a_t);
  std::array<double, 4> cost;
  for (int q = 0; q < 4; ++q) cost[size_t(q)] = fit_distance(fit_surface(place(S.U, a_t - a_s + q * 0.5 * M_PI), S.F, L, M, TS, {0.4, 0.2}, 2), S.F, M, TS);
  const double least = *std::min_element(cost.begin(), cost.end());
  int best = -1;
  for (int q = 0; q < 4; ++q) {
    const bool close = cost[size_t(q)] <= 1.15 * least;  // a tie, for the toes to break
    const bool facing = (front_s * turn(a_t - a_s + q * 0.5 * M_PI).transpose()).dot(front_t) >= -0.5;
    if (close && facing && (best < 0 || cost[size_t(q)] < cost[size_t(best)])) best = q;
  }
  if (best < 0) best = int(std::min_element(cost.begin(), cost.end()) - cost.begin());
  const double best_turn = a_t - a_s + best * 0.5 * M_PI;
  Eigen::MatrixXd X0 = place(S.U, best_turn), K0 = place(Ks, best_turn);

  // --- 1b. limbs: the source's limb bones turned onto the target's (keypoint skinning of the
  // turned source), so that arms held out fit arms that hang.
  double limbs_turned = 0;
  if (Kt_auto.size() && opt.pose_limbs) {
    const Eigen::MatrixXd G = limbs_turned_onto(K0, Kt_auto, limbs_turned);
    if (limbs_turned > 0) {
      X0 = KeypointSkinning(Mesh{X0, Fs}, KeypointMatrix(K0)).deform(KeypointMatrix(G));
      K0 = keypoint_positions(X0, Fs, source);
    }
  }

  // --- 2. surface.
  const Eigen::MatrixXd X = fit_surface(X0, S.F, L, M, TS, {0.4, 0.25, 0.15, 0.1, 0.07, 0.05, 0.035, 0.025, 0.015}, 2);

  // --- 3. faces: each target face takes the deformed source face nearest to it.
  const Eigen::MatrixXd CsX = face_centroids(X, Fs);  // every source face (zero-area ones too)
  const Eigen::MatrixXd NsX = unit_rows(face_area_vectors(X, Fs));
  const Eigen::MatrixXd CsX0 = face_centroids(X0, Fs);
  const Eigen::MatrixXd Ct = face_centroids(T.U, Ft), Nt = unit_rows(face_area_vectors(T.U, Ft));
  const Nearest land = nearest(Ct, Nt, CsX, NsX);
  std::vector<std::vector<int>> keys_of(size_t(Fs.rows()));
  for (int k = 0; k < kNumKeypoints; ++k)
    for (int f : source.faces[size_t(k)]) keys_of[size_t(f)].push_back(k);
  AnnotationTransfer out;
  for (Eigen::Index g = 0; g < Ft.rows(); ++g)
    if (T.main[size_t(g)])  // a part off the body (a hat) is no keypoint's
      for (int k : keys_of[size_t(land.index[g])]) out.annotation.faces[size_t(k)].push_back(int(g));
  // where each source keypoint lands (the deformed source's keypoint), and the fit of its faces
  Eigen::MatrixXd Kx(kNumKeypoints, 3);
  const Nearest fit = nearest(CsX, NsX, TS.P, TS.N);
  std::array<double, kNumKeypoints> c_fit{}, c_stretch{}, c_agree{}, plane_cm{};
  const Eigen::VectorXd A0 = 0.5 * face_area_vectors(X0, Fs).rowwise().norm(), A1 = 0.5 * face_area_vectors(X, Fs).rowwise().norm();
  for (int k = 0; k < kNumKeypoints; ++k) {
    const auto& fs = source.faces[size_t(k)];
    Eigen::RowVector3d m = Eigen::RowVector3d::Zero();
    for (int f : fs) m += CsX.row(f);
    Kx.row(k) = m / double(fs.size());
    // fit and stretch over the keypoint's faces and every source face within 10 cm of it
    std::vector<char> region(size_t(Fs.rows()), 0);
    for (int f : fs) region[size_t(f)] = 1;
    for (Eigen::Index f = 0; f < Fs.rows(); ++f)
      if ((CsX0.row(f) - K0.row(k)).squaredNorm() < 0.01) region[size_t(f)] = 1;
    double plane = 0, a0 = 0, a1 = 0;
    for (Eigen::Index f = 0; f < Fs.rows(); ++f) {
      if (!region[size_t(f)]) continue;
      const int j = fit.index[f];
      plane += A0[f] * (fit.dist2[f] >= kFar ? 0.1 : std::abs((CsX.row(f) - TS.P.row(j)).dot(TS.N.row(j))));
      a0 += A0[f], a1 += A1[f];
    }
    plane_cm[size_t(k)] = a0 > 0 ? 100 * plane / a0 : 0;
    c_fit[size_t(k)] = clamp01(1 - plane_cm[size_t(k)] / 8.0);
    c_stretch[size_t(k)] = a0 > 0 ? clamp01(1 - std::abs(std::log(std::max(a1, 1e-300) / a0)) / std::log(32.0)) : 1.0;
    auto& tf = out.annotation.faces[size_t(k)];
    if (tf.empty()) {
      Eigen::Index g = 0;
      (Ct.rowwise() - Kx.row(k)).rowwise().squaredNorm().minCoeff(&g);
      tf.push_back(int(g));
    }
  }
  // --- 4. joints: keypoints made by the depth-radius rule placed by their joints.
  if (As.joints.size())
    place_by_joints(S, Fs, source, T, (As.joints.rowwise() - S.origin) * S.scale, (At.joints.rowwise() - T.origin) * T.scale,
                    body_frame(As.left), body_frame(At.left), opt.joint_noise, out.annotation, out.by_joint);
  const Eigen::MatrixXd Kt = keypoint_positions(T.U, Ft, out.annotation);
  // (a keypoint placed by its joint rests on --auto's reading of the target instead: its faces
  // follow the target's build where the source's landing follows the source's)
  for (int k = 0; k < kNumKeypoints; ++k)
    c_agree[size_t(k)] = out.by_joint[size_t(k)] ? clamp01(At.confidence[size_t(k)]) : clamp01(1 - (Kt.row(k) - Kx.row(k)).norm() / 0.25);

  // --- the source's skeleton kept: left stays left of right, no bone reversed or resized twofold.
  std::array<double, kNumKeypoints> c_order;
  std::array<std::string, kNumKeypoints> disorder;  // why c_order is 0
  c_order.fill(1.0);
  const auto& names = keypoint_names();
  const auto& parents = keypoint_parents();
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (names[size_t(k)].rfind("left_", 0) == 0) {
      const int r = find_keypoint("right_" + names[size_t(k)].substr(5));
      const Eigen::RowVector3d ds = K0.row(k) - K0.row(r), dt = Kt.row(k) - Kt.row(r);
      if (ds.norm() > 0.03 && ds.dot(dt) < 0) {
        c_order[size_t(k)] = c_order[size_t(r)] = 0;
        disorder[size_t(k)] = disorder[size_t(r)] = "it lands on the wrong side of '" + names[size_t(r)] + "' (left and right swapped)";
      }
    }
    const int p = parents[size_t(k)];
    if (p < 0) continue;
    const Eigen::RowVector3d bs = K0.row(k) - K0.row(p), bt = Kt.row(k) - Kt.row(p);
    if (bs.norm() > 0.03 && bs.dot(bt) < -0.5 * bs.norm() * bt.norm())
      c_order[size_t(k)] = 0, disorder[size_t(k)] = "its bone from '" + names[size_t(p)] + "' turns back";
    // a limb's bone (thigh, shin, upper arm, forearm) keeps its length within a factor 2
    if (limb_bone_from(p, false) && bs.norm() > 0.05 && (bt.norm() > 2 * bs.norm() || bt.norm() < 0.5 * bs.norm()))
      c_order[size_t(k)] = 0, disorder[size_t(k)] = "its bone from '" + names[size_t(p)] + "' is " + std::to_string(int(std::lround(100 * bt.norm()))) +
                                                    " cm long where the source's is " + std::to_string(int(std::lround(100 * bs.norm())));
  }
  for (int k = 0; k < kNumKeypoints; ++k)
    out.confidence[size_t(k)] = std::min({c_fit[size_t(k)], c_stretch[size_t(k)], c_agree[size_t(k)], c_order[size_t(k)]});
  out.keypoints = (Kx / T.scale).rowwise() + T.origin;
  out.deformed_source = (X / T.scale).rowwise() + T.origin;
  out.heading_degrees = std::remainder(best_turn * 180 / M_PI, 360.0);
  out.limbs_turned_degrees = limbs_turned;
  out.limbs_not_read = limbs_not_read;
  out.joints_not_read = joints_not_read;
  out.fit_cm = 100 * fit_distance(X, S.F, M, TS);
  for (int k = 0; k < kNumKeypoints; ++k) {
    const size_t i = size_t(k);
    if (out.confidence[i] >= opt.min_confidence) continue;
    const std::string why = c_order[i] < opt.min_confidence ? disorder[i]
                            : c_fit[i] < opt.min_confidence ? "the source's surface around it does not fit the target's (" + std::to_string(int(std::lround(plane_cm[i]))) + " cm off on average)"
                            : c_stretch[i] < opt.min_confidence ? "fitting the source stretches or shrinks its surface there more than 5.7-fold"
                            : out.by_joint[i] ? "--auto's reading of the target's joint, where the source's is carried, is unsure"
                                                                : "the target faces found for it disagree with where it lands";
    const std::string unposed = limbs_not_read.empty() ? "" : "; the source's limbs were kept as they are: " + limbs_not_read;
    throw AnnotationTransferRefused(k, why + " (confidence " + std::to_string(out.confidence[i]) + ")" + unposed);
  }
  return out;
}

}  // namespace smf
