#pragma once
// auto_annotate_humanoid(V, F) -> the 22 SMPL-order keypoints of a standing humanoid (T- or
// A-pose, Y up, any facing about Y, any tessellation, several components, any genus), found from
// the geometry alone, with a confidence per keypoint and the keypoint faces (annotation_from_joints
// with the radius rule of the generated characters: 1.35 x the joint's depth below the surface).
// A mesh it cannot read as a humanoid is refused with AutoAnnotationRefused, naming the keypoint
// that failed and why.
//
// How (all in a frame scaled to 1.7 m, soles at y = 0; distances are shortest paths on
// vertex_graph, components joined at their nearest vertices):
//  0. The body: body_faces (the largest component and the parts of it modelled apart; wings, hair
//     strands, a floating hat are left out, AutoAnnotation::left_out), of the surface with its
//     coincident vertices welded (weld_vertices: pieces such as legs, torso, arms and head
//     modelled as meshes of their own whose seams repeat the same positions read as one).
//  1. Extremities: the head top is the highest point; six candidates by farthest-point sampling
//     from it and the vertex nearest the surface's centroid: the two lowest are the feet, the two
//     farthest apart along the surface of those above the knees the finger tips (refused: a third extremity as low
//     as the feet and far from both, i.e. four legs; no feet at the bottom; no hands). A further
//     candidate far from all five ends an appendage (long hair, a tail): its branch, up to where
//     the ring around it widens into the body, is left out and the body read again.
//  2. Crotch: the vertex minimising the larger of its distances to the two toes (where the legs
//     meet). Facing: across the line from hip to hip (each where its thigh's axis reaches the
//     hip's height, step 3), the way the toes point from the shins (horizontal slices); left is +X.
//  3. Legs: horizontal slices of each leg (the faces nearer to its toe than to the other toe, away
//     from the hands): the knee and upper thigh centres (a bent knee towards where the shin's and
//     the thigh's axes meet); the hip a fixed height above the crotch, on the thigh's axis
//     (through those two centres); ankle and foot at fixed heights above the foot's own sole, on the shin's
//     line and towards the toe.
//  4. Arms: rings at growing distance t from each finger tip (contour_centroid of the distance
//     field): their centres are the arm's axis; the ring's length jumps where it reaches the
//     torso (the armpit): shoulder there (a level arm's, T- or A-pose, where the axis reaches a width
//     set by the chest's; above the axis by more the more the upper arm hangs), wrist a hand's
//     length from the tip, elbow between (on a bent arm, towards where forearm and upper arm's
//     axes meet).
//  5. Trunk: pelvis above the hips; spine1-3 and neck at fixed fractions from the pelvis to the
//     neck (the neck as far above the pelvis as the shoulders are over 0.9), on the centres of
//     horizontal slices of the trunk (arms and legs masked out, and an arm hanging beside the
//     trunk left out as a loop of its own; spine1 and spine2 at fractions of the slice's depth
//     and the waist's width in front of the back, which a belly leaves; spine3 on spine2's x);
//     head above the neck; collars between neck and shoulders.
// A keypoint's confidence is the weakest of the cues it rests on (0..1): the crotch's height in
// the human range, how clearly the feet point one way (facing, left and right), the armpit found
// and the upper arm's length.
// The fractions follow the project's skeleton (data/synth/skeleton.hpp) and were tuned on generated
// characters of seeds 1-8, the offsets re-tuned on seeds 1-8 and 41-80 (eval/probes/joint_bias.cpp;
// eval/annotation/README.md measures others, genus-1 ones, sydney.md2).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/body_faces.hpp"
#include "smf/data/keypoints/contour_centroid.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoint_sensitivity.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/data/keypoints/vertex_graph.hpp"
#include "smf/geom/face_areas.hpp"
#include "smf/geom/weld_vertices.hpp"

namespace smf {

// Thrown when the mesh cannot be read as a humanoid; `keypoint` is the one that failed.
struct AutoAnnotationRefused : std::runtime_error {
  int keypoint;
  std::string why;
  AutoAnnotationRefused(int k, const std::string& why_)
      : std::runtime_error("cannot annotate as a humanoid: keypoint '" + keypoint_names()[size_t(k)] + "': " + why_), keypoint(k), why(why_) {}
};

// What the landmarks measured, in the working frame (1.7 m tall, soles at y = 0, metres), for
// reports and tuning: named values and each arm's axis (ring centres at t = 0.01, 0.02, ... m from
// the finger tip, canonical frame: x left, y up, z front).
struct AutoAnnotationTrace {
  std::vector<std::pair<std::string, double>> values;
  std::array<std::vector<Eigen::RowVector3d>, 2> arm_axis;  // left, right
  Eigen::MatrixXd joints;  // 22 by 3, the working frame
  std::vector<Eigen::RowVector3d> extremities;  // the five tips as found (working frame before the facing)
  Eigen::RowVector3d origin = Eigen::RowVector3d::Zero();  // working = ((mesh - origin) * scale) * rotation
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

struct AutoAnnotationOptions {
  double min_confidence = 0.5;  // refuse when a keypoint's confidence is below this
  double radius_scale = kDepthRadiusScale;  // annotation radius = radius_scale x joint depth (character_annotation's rule)
  AutoAnnotationTrace* trace = nullptr;  // filled when set
};

struct AutoAnnotation {
  Eigen::MatrixXd joints;                      // 22 by 3 interior joint positions, mesh coordinates
  std::array<double, kNumKeypoints> confidence{};  // 0..1 per keypoint
  std::array<double, kNumKeypoints> sensitivity{};  // per keypoint, how far its faces' centroid moves per cm its joint moves
                                                   // (keypoint_sensitivity, 1 cm at 1.7 m): 3 or more, check it
  KeypointAnnotation annotation;               // the keypoint faces
  Eigen::Vector3d facing = Eigen::Vector3d::UnitZ();  // the character's front, mesh coordinates
  Eigen::Vector3d left = Eigen::Vector3d::UnitX();
  std::vector<int> left_out;  // faces not read as the body (wings, hair strands, a branch of hair, a floating hat), ascending
};

namespace auto_annotation_detail {

constexpr double kHeight = 1.7;       // the working frame's height
constexpr double kSpineBehind = 0.006;  // the spine lies this far behind the trunk section's centre
// The lower spine lies in front of the back by fractions of the section's depth and width, not at
// the section's centre: a belly deepens the section in front only. spine1 by these (set on seeds
// 1-8 and 41-80 for spine1 and spine2, eval/probes/spine_depth.cpp: 0.3 / 1.0 cm off mean / worst
// there, the centroid rule 1.1 / 3.9):
constexpr double kLowerSpineDepth = 0.126, kLowerSpineWidth = 0.256;
// spine2 by its section's depth and the waist's width (spine1's section): its own section's width
// follows the arms (narrower by up to 7 cm in an A-pose than in the T-pose). Set on T-poses of seeds
// 1-8 and 41-80 (eval/probes/trunk_trace.cpp, trunk_trace_fit.py): 0.21 / 0.67 cm off there, A-poses
// of seeds 41-80 0.27 / 1.04, against 0.32 / 1.02 and 0.65 / 1.94 by its own section's width.
constexpr double kSpine2Depth = 0.113, kSpine2Waist = 0.284;
constexpr double kHandLength = 0.16;  // wrist joint to finger tip (the generated characters' 0.095 x height)
constexpr double kShortUpperArm = 0.135;  // an upper arm (shoulder to elbow) this short has confidence 0.5
constexpr double kArmSymmetry = 0.6;  // an upper arm this fraction of the other's length has confidence 0.5
// A level arm's shoulder lies kShoulderOut + kShoulderOfChest x the chest's half-width out from the
// midline, searched for up to kShoulderSearch inside the armpit ring (set on seeds 1-8 and 41-80:
// 0.9 / 2.6 cm off in x, mean / worst; eval/probes/shoulder_width.cpp). An arm is level where its
// axis over those kShoulderSearch runs kLevelArm times as far across as up or more (a T- or an
// A-pose: 45 degrees). A-poses of seeds 41-80 (POSED_SEEDS="$(seq -s' ' 41 80)" eval/annotation/run.sh),
// left / right shoulder 2.4 / 8.1, 2.4 / 7.1 -> 2.3 / 9.9, 2.1 / 6.9 cm, elbows 1.6 / 8.0, 1.3 / 3.9 ->
// 1.3 / 8.0, 1.0 / 3.5 against the factor 2 that left A-poses to the armpit rule; 0.3-1.0 alike
// there, 1.0 the better on idle poses and sydney.md2.
constexpr double kShoulderOut = 0.112, kShoulderOfChest = 0.40, kShoulderSearch = 0.10;
constexpr double kLevelArm = 1.0;
// The shoulder lies 1.1 cm above the arm's axis at the armpit ring, and kShoulderHang x the sine of
// the upper arm's slope more where the arm hangs (the axis from 20 to 5 cm outside the armpit; set on
// T-poses of seeds 1-8 and 41-80 and A-poses of 41-80, eval/probes/trunk_trace.cpp: A-poses 1.05 /
// 3.63 -> 0.71 / 2.53 cm off in height, T-poses unchanged).
constexpr double kShoulderHang = 0.0152;
// ... and kShoulderTop - kShoulderTopHang x that sine below the surface above it (the first crossing
// of the vertical line from the joint found, within kShoulderTopReach); the shoulder's height is the
// mean of the two. Set on T-, A- and idle poses of seeds 1-8 and 41-80 (eval/probes/trunk_trace.cpp
// and trunk_trace_fit.py, eval/probes/README.md: heights on T-poses of those seeds and A- and idle
// poses of 41-80 0.48 / 1.59, 0.71 / 2.53, 1.32 / 7.76 cm off by the axis alone, 0.22 / 0.64, 0.53 /
// 1.39, 0.94 / 7.35 by both; on seeds 11-35 and 81-120 0.56 / 2.19, 0.85 / 2.32, 1.32 / 5.73 -> 0.24 /
// 0.91, 0.44 / 1.35, 0.95 / 5.07).
constexpr double kShoulderTop = 0.0596, kShoulderTopHang = 0.0111, kShoulderTopReach = 0.15;
// A bent elbow: the axes of forearm and upper arm (each from kBendClear off the wrist's ring, 2 x
// kBendClear off the shoulder's, to 2 x kBendClear off the elbow's ring) kBentElbow degrees apart or
// more, meeting within kBendReach of the elbow's ring. kBendShare set on idle poses of seeds 41-80
// (62 elbows bent 25-149 degrees; least squares there 0.61, on seeds 81-120 0.57:
// eval/probes/bend_share.cpp).
constexpr double kBendClear = 0.03, kBentElbow = 25, kBendReach = 0.08, kBendShare = 0.65;
// A bent knee: the shin's axis (slices 12 and 24 cm above the sole) and the thigh's (the thigh's
// slice and 12 cm below it) kBentKnee degrees apart or more, meeting within kKneeReach of the knee's
// slice; the joint kKneeShare of the way there (set on idle poses of seeds 41-80, whose bent knees
// lower the knee below the fixed fraction of the leg: knee joints 1.2 / 4.8, 1.4 / 4.6 -> 0.9 / 3.2,
// 1.1 / 2.4 cm off there, `joint_bias human-idle 41 80`; 1.7 / 5.9, 1.5 / 6.0 -> 1.1 / 3.3, 1.1 / 2.6
// on seeds 81-120).
constexpr double kBentKnee = 20, kKneeReach = 0.10, kKneeShare = 0.5;
// A ring from a tip that grows to kRingJump x its length along the limb has reached the body (the
// armpit; an appendage's root).
constexpr double kRingJump = 2.2;
// A third extremity within kThirdLeg x the height of the second foot's is a third leg; one higher
// (hair to the calves: faerie.md2's at 11%) may be an appendage. A candidate kAppendageAway or
// more from the head, the hands, the feet and the centre is one where a branch leads to it.
constexpr double kThirdLeg = 0.06, kAppendageAway = 0.4;
// At most kMaxAppendages are left out, each under kAppendageArea of the body's area (faerie.md2's hair: 0.33).
constexpr int kMaxAppendages = 4;
constexpr double kAppendageArea = 0.4;
constexpr double kBranchLength = 2;  // a branch runs kBranchLength x its ring's length or more: no bump
constexpr double kTrunkLoop = 0.6;  // a trunk slice keeps its loops this long against the longest (trunk_section)

inline double clamp01(double x) { return std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0); }

// The lowest point of the surface above p on the vertical line through it (+inf if none): C #V by
// 3 vertices (y up), F #F by 3 faces.
inline double surface_above(const Eigen::MatrixXd& C, const Eigen::MatrixXi& F, const Eigen::RowVector3d& p) {
  double lowest = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = C.row(F(f, 0)), b = C.row(F(f, 1)), c = C.row(F(f, 2));
    const double det = (b.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (b.z() - a.z());
    if (std::abs(det) < 1e-12) continue;  // a face seen edge-on from above
    const double u = ((p.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (p.z() - a.z())) / det;
    const double w = ((b.x() - a.x()) * (p.z() - a.z()) - (p.x() - a.x()) * (b.z() - a.z())) / det;
    if (u < 0 || w < 0 || u + w > 1) continue;
    const double y = a.y() + u * (b.y() - a.y()) + w * (c.y() - a.y());
    if (y > p.y()) lowest = std::min(lowest, y);
  }
  return lowest;
}

// Faces with at least two of their vertices satisfying pred.
template <class Pred>
std::vector<char> face_mask(const Eigen::MatrixXi& F, Pred pred) {
  std::vector<char> m(size_t(F.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) m[size_t(f)] = int(pred(F(f, 0))) + int(pred(F(f, 1))) + int(pred(F(f, 2))) >= 2;
  return m;
}

// The trunk's horizontal slice at height y: the slice's loops of kTrunkLoop x the longest's length
// or more (an arm hanging beside the trunk, as in an A-pose, is a shorter loop of its own: A-poses
// of seeds 41-80, spine2 / spine3 3.5 / 17.9, 3.9 / 11.6 -> 2.9 / 11.8, 2.3 / 6.9 cm; a hole through
// the trunk leaves two loops of about one length, both kept).
inline Contour trunk_section(const Eigen::MatrixXd& C, const Eigen::MatrixXi& F, const Eigen::VectorXd& Y, double y,
                             const std::vector<char>& trunk) {
  const std::vector<Contour> loops = contour_loops(C, F, Y, y, trunk);
  double longest = 0;
  for (const Contour& l : loops) longest = std::max(longest, l.length);
  Contour c;
  for (const Contour& l : loops)
    if (l.length >= kTrunkLoop * longest && l.length > 0) c.add(l);
  c.finish();
  return c;
}

// p moved `share` of the way to where the lines a0-a1 and b0-b1 come closest, where the two lie
// min_degrees apart or more and come closest within `reach` of p; else p. A bent limb's joint: the
// sections' centres cut the bend's inside, the two axes meet outside it.
inline Eigen::RowVector3d toward_bend(const Eigen::RowVector3d& p, const Eigen::RowVector3d& a0, const Eigen::RowVector3d& a1,
                                      const Eigen::RowVector3d& b0, const Eigen::RowVector3d& b1, double min_degrees, double reach,
                                      double share) {
  if (!((a1 - a0).norm() > 1e-9 && (b1 - b0).norm() > 1e-9)) return p;
  const Eigen::RowVector3d da = (a1 - a0).normalized(), db = (b1 - b0).normalized();
  const double c = da.dot(db);  // the closest points of the two lines: a0 + s da, b0 + t db
  if (!(c < std::cos(min_degrees * M_PI / 180))) return p;
  const Eigen::RowVector3d w = a0 - b0;
  const double s = (c * db.dot(w) - da.dot(w)) / (1 - c * c), t = (db.dot(w) - c * da.dot(w)) / (1 - c * c);
  const Eigen::RowVector3d bend = 0.5 * (a0 + s * da + b0 + t * db);
  return (bend - p).norm() < reach ? Eigen::RowVector3d(p + share * (bend - p)) : p;
}

// The elbow: 47% of the way from the wrist's ring to the shoulder's (t_w, t_sh: distances from
// the finger tip), towards the bend on a bent arm (bent elbows of idle poses 41-80 lie 2.9 / 6.6 cm
// off, mean / worst, at the ring's centre, 2.3 / 5.3 where the axes meet, 1.7 / 4.8 between).
template <class Axis>
Eigen::RowVector3d elbow_at_bend(const Axis& at, double t_w, double t_sh) {
  const double t_e = t_w + 0.47 * (t_sh - t_w);
  return toward_bend(at(t_e), at(t_w + kBendClear), at(t_e - 2 * kBendClear), at(t_e + 2 * kBendClear), at(t_sh - 2 * kBendClear),
                     kBentElbow, kBendReach, kBendShare);
}

// F's rows `faces` (#faces by 3).
inline Eigen::MatrixXi face_rows(const Eigen::MatrixXi& F, const std::vector<int>& faces) {
  Eigen::MatrixXi out(Eigen::Index(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i) out.row(Eigen::Index(i)) = F.row(faces[i]);
  return out;
}

// a, made on face_rows(F, kept), in F's face indices, with F's faces `dropped` left out as well.
inline AutoAnnotation on_faces_of(AutoAnnotation a, const std::vector<int>& kept, const std::vector<int>& dropped) {
  for (std::vector<int>& faces : a.annotation.faces)
    for (int& f : faces) f = kept[size_t(f)];
  for (int& f : a.left_out) f = kept[size_t(f)];
  a.left_out.insert(a.left_out.end(), dropped.begin(), dropped.end());
  std::sort(a.left_out.begin(), a.left_out.end());
  return a;
}

inline AutoAnnotation annotate_standing(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const AutoAnnotationOptions& opt,
                                        int appendages_left = kMaxAppendages);

}  // namespace auto_annotation_detail

// Vertices closer than this x the mesh's height are read as one (weld_vertices).
constexpr double kWeldTolerance = 1e-5;

// V  #V by 3 vertices (Y up, standing), F  #F by 3 faces
inline AutoAnnotation auto_annotate_humanoid(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                             const AutoAnnotationOptions& opt = {}) {
  if (V.cols() != 3 || F.cols() != 3) throw std::invalid_argument("auto_annotate_humanoid: V and F must have 3 columns");
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()))
    throw std::invalid_argument("auto_annotate_humanoid: a face index is outside [0, " + std::to_string(V.rows()) + ")");
  if (!V.allFinite()) throw std::invalid_argument("auto_annotate_humanoid: a vertex is not finite");
  // pieces whose seams repeat the same positions (legs, torso, arms and head modelled apart) read
  // as one surface; the faces keep their order, so the annotation indexes F
  const double height = V.rows() ? V.col(1).maxCoeff() - V.col(1).minCoeff() : 0.0;
  const Eigen::MatrixXi W = weld_vertices(V, F, kWeldTolerance * height);
  // the skeleton is read from the body alone: wings, hair strands, a floating hat are left out
  const std::vector<int> body = body_faces(V, W);  // ascending
  std::vector<int> apart;
  for (int f = 0, i = 0; f < int(F.rows()); ++f)
    if (i < int(body.size()) && body[size_t(i)] == f) ++i;
    else apart.push_back(f);
  try {
    using namespace auto_annotation_detail;
    return on_faces_of(annotate_standing(V, face_rows(W, body), opt), body, apart);
  } catch (const AutoAnnotationRefused& e) {
    // A mesh lying down (Z up, as some tools export) fails wherever its extremities first look
    // wrong: every refusal of one says why.
    const std::string lying = lying_down_note(V);
    if (lying.empty()) throw;
    throw AutoAnnotationRefused(e.keypoint, e.why + " (" + lying + ")");
  }
}

namespace auto_annotation_detail {

inline AutoAnnotation annotate_standing(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const AutoAnnotationOptions& opt,
                                        int appendages_left) {
  const int nv = int(V.rows());
  if (F.rows() < 20) throw std::invalid_argument("auto_annotate_humanoid: the body has " + std::to_string(F.rows()) + " faces; too few for a body");
  enum { kPelvis = 0, kLHip = 1, kRHip = 2, kSpine1 = 3, kLKnee = 4, kRKnee = 5, kSpine2 = 6, kLAnkle = 7, kRAnkle = 8,
         kSpine3 = 9, kLFoot = 10, kRFoot = 11, kNeck = 12, kLCollar = 13, kRCollar = 14, kHead = 15, kLShoulder = 16,
         kRShoulder = 17, kLElbow = 18, kRElbow = 19, kLWrist = 20, kRWrist = 21 };

  // --- working frame: soles on y = 0, 1.7 m tall, centred in x and z.
  std::vector<char> used(size_t(nv), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) used[size_t(F(f, c))] = 1;
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int v = 0; v < nv; ++v)
    if (used[size_t(v)]) lo = lo.cwiseMin(V.row(v)), hi = hi.cwiseMax(V.row(v));
  const double height = hi.y() - lo.y();
  if (!(height > 0)) throw std::invalid_argument("auto_annotate_humanoid: the mesh is flat along Y (Y must be up)");
  const double s = kHeight / height;
  const Eigen::RowVector3d origin(0.5 * (lo.x() + hi.x()), lo.y(), 0.5 * (lo.z() + hi.z()));
  Eigen::MatrixXd U = (V.rowwise() - origin) * s;
  for (int v = 0; v < nv; ++v)
    if (!used[size_t(v)]) U.row(v).setZero();

  const VertexGraph G = vertex_graph(U, F);
  const Eigen::VectorXd A = face_areas(U, F);
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) centroid += A[f] * (U.row(F(f, 0)) + U.row(F(f, 1)) + U.row(F(f, 2))) / 3.0;
  centroid /= std::max(A.sum(), 1e-300);
  int seed = -1;
  for (int v = 0; v < nv; ++v)
    if (used[size_t(v)] && (seed < 0 || (U.row(v) - centroid).squaredNorm() < (U.row(seed) - centroid).squaredNorm())) seed = v;

  // --- 1. extremities: the head top is the highest point; then six candidates by farthest-point
  // sampling from it and the centre. The feet are the two lowest, the hands the two farthest apart
  // along the surface of those above the knees: hand to hand runs over both arms, where an elbow
  // or a ponytail is nearer the middle (by their spread across the floor an elbow held out beat a
  // hand hanging in front: 20 of the 40 measured idle poses were refused for it, eval/annotation/).
  int top = -1;
  for (int v = 0; v < nv; ++v)
    if (used[size_t(v)] && (top < 0 || U(v, 1) > U(top, 1))) top = v;
  std::vector<int> tip = {top};
  std::vector<Eigen::VectorXd> dist = {graph_distances(G, {top})};
  const Eigen::VectorXd from_centre = graph_distances(G, {seed});
  Eigen::VectorXd dmin = from_centre.cwiseMin(dist[0]);
  for (int i = 0; i < 6; ++i) {
    int best = -1;
    for (int v = 0; v < nv; ++v)
      if (used[size_t(v)] && std::isfinite(dmin[v]) && (best < 0 || dmin[v] > dmin[best])) best = v;
    if (best < 0 || !(dmin[best] > 0)) break;
    tip.push_back(best);
    dist.push_back(graph_distances(G, {best}));
    dmin = dmin.cwiseMin(dist.back());
  }
  if (opt.trace)
    for (int t : tip) opt.trace->extremities.push_back(U.row(t));
  auto tipy = [&](int i) { return U(tip[size_t(i)], 1); };
  std::vector<int> order;  // candidates by height
  for (int i = 1; i < int(tip.size()); ++i) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return tipy(a) < tipy(b); });
  const int iHead = 0;
  if (order.size() < 4) throw AutoAnnotationRefused(kLWrist, "fewer than five extremities (a head, two hands, two feet)");
  const int iFa = order[0], iFb = order[1];
  if (tipy(iFb) > 0.15 * kHeight)
    throw AutoAnnotationRefused(kLFoot, "two extremities should be feet at the bottom of the mesh; the second lowest is at " +
                                            std::to_string(int(100 * tipy(iFb) / kHeight)) + "% of the height");
  if (dist[size_t(iFa)][tip[size_t(iFb)]] < 0.3)
    throw AutoAnnotationRefused(kRFoot, "the two lowest extremities are on one foot: the mesh has one leg");
  // a third low extremity far from both feet is a third leg
  for (size_t j = 2; j < order.size(); ++j) {
    const int i = order[j];
    if (tipy(i) < tipy(iFb) + kThirdLeg * kHeight && dist[size_t(iFa)][tip[size_t(i)]] > 0.5 && dist[size_t(iFb)][tip[size_t(i)]] > 0.5)
      throw AutoAnnotationRefused(kLWrist, "a third extremity lies as low as the feet (at " + std::to_string(int(100 * tipy(i) / kHeight)) +
                                               "% of the height), far from both: more than two legs, not a standing humanoid");
  }
  int iHa = -1, iHb = -1;
  double spread = -1;
  for (size_t j = 2; j < order.size(); ++j)
    for (size_t k = j + 1; k < order.size(); ++k) {
      const int a = order[j], b = order[k];
      if (tipy(a) < 0.3 * kHeight || tipy(b) < 0.3 * kHeight) continue;
      const double d = dist[size_t(a)][tip[size_t(b)]];
      if (d > spread) spread = d, iHa = a, iHb = b;
    }
  if (iHa < 0) throw AutoAnnotationRefused(kLWrist, "no two extremities above the knees to be hands");
  if (tipy(iHead) - std::max(tipy(iHa), tipy(iHb)) < 0.02 * kHeight)
    throw AutoAnnotationRefused(kHead, "a hand reaches the top of the mesh: arms raised above the head are not a T- or A-pose");
  // --- 1b. an appendage: a candidate that is none of the five and lies kAppendageAway or more from
  // each of them and from the centre (hair down to the calves, a tail) ends a branch of its own,
  // which joins the body where the ring at distance t from its tip first grows to kRingJump x its
  // median length 10-30 cm from the tip (the armpit's rule, step 4; searched up to kAppendageAway
  // past the centre's distance: a tail's root lies by the centre), kBranchLength x that length or
  // further from the tip (a bump's rings widen at once). The body is read again without the
  // branch's faces (faerie.md2: her hair, from the head to the calves behind the back and the legs,
  // drew the trunk's and the legs' slices; a tail behind the legs did alike: tests).
  for (int i = 1; i < int(tip.size()) && appendages_left > 0; ++i) {
    if (i == iFa || i == iFb || i == iHa || i == iHb) continue;
    const int t_i = tip[size_t(i)];
    bool away = from_centre[t_i] >= kAppendageAway;
    for (int j : {iHead, iFa, iFb, iHa, iHb}) away = away && dist[size_t(j)][t_i] >= kAppendageAway;
    if (!away) continue;
    const Eigen::VectorXd& d = dist[size_t(i)];
    auto ring = [&](int cm) { return contour_centroid(U, F, d, 0.01 * cm).length; };
    std::vector<double> near;
    for (int cm = 10; cm <= 30; ++cm) near.push_back(ring(cm));
    std::nth_element(near.begin(), near.begin() + long(near.size() / 2), near.end());
    const double usual = near[near.size() / 2];
    int root = -1;
    for (int cm = 31; 0.01 * cm < from_centre[t_i] + kAppendageAway && root < 0; ++cm)
      if (ring(cm) > kRingJump * usual) root = cm;
    if (root < 0 || !(0.01 * root >= kBranchLength * usual)) continue;
    const std::vector<char> branch = face_mask(F, [&](int v) { return d[v] < 0.01 * root; });
    std::vector<int> rest, cut;  // face indices into F
    double cut_area = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      (branch[size_t(f)] ? cut : rest).push_back(int(f));
      if (branch[size_t(f)]) cut_area += A[f];
    }
    if (cut.empty() || cut_area > kAppendageArea * A.sum()) continue;
    if (opt.trace) opt.trace->extremities.clear();
    return on_faces_of(annotate_standing(V, face_rows(F, rest), opt, appendages_left - 1), rest, cut);
  }
  const double c_ext = 1.0;
  const Eigen::VectorXd &dFa = dist[size_t(iFa)], &dFb = dist[size_t(iFb)], &dHa = dist[size_t(iHa)], &dHb = dist[size_t(iHb)];

  // --- 2. crotch and facing.
  int crotch = -1;
  for (int v = 0; v < nv; ++v)
    if (used[size_t(v)] && std::isfinite(dFa[v]) && (crotch < 0 || std::max(dFa[v], dFb[v]) < std::max(dFa[crotch], dFb[crotch]))) crotch = v;
  const double crotch_y = U(crotch, 1);
  const double c_crotch = clamp01(std::min((crotch_y - 0.25 * kHeight), (0.62 * kHeight - crotch_y)) / (0.05 * kHeight));
  if (c_crotch < opt.min_confidence)
    throw AutoAnnotationRefused(kPelvis, "the legs meet at " + std::to_string(int(100 * crotch_y / kHeight)) +
                                             "% of the height (a humanoid's crotch is at 30-57%)");
  const Eigen::VectorXd Y = U.col(1);
  // each leg: the faces nearer its toe than the other's, away from the hands (a hand hanging
  // against the thigh crosses its slices; the trunk's slices leave them out alike)
  auto off_hands = [&](int v) { return dHa[v] > 0.5 * dHa[crotch] && dHb[v] > 0.5 * dHb[crotch]; };
  const std::vector<char> leg_a = face_mask(F, [&](int v) { return dFa[v] < dFb[v] && off_hands(v); });
  const std::vector<char> leg_b = face_mask(F, [&](int v) { return dFb[v] < dFa[v] && off_hands(v); });
  auto slice = [&](const std::vector<char>& mask, double y) { return contour_centroid(U, F, Y, y, mask); };
  // Each leg's sections: the thigh 8 cm below the crotch, the knee and the shin at fixed heights;
  // the hip 9.5 cm above the crotch, within the heights humans have (legs fused by a coarse
  // tessellation put the crotch too low); the ankle 8 cm above the sole (the mean offsets on the
  // tuning bodies: eval/probes/joint_bias.cpp).
  const double shin_y = 0.2 * crotch_y, thigh_y = crotch_y - 0.08;
  const double hy = std::clamp(crotch_y + 0.095, 0.49 * kHeight, 0.57 * kHeight);
  const double ankle_y = 0.080, knee_y = ankle_y + 0.47 * (hy - ankle_y);
  // Each foot's own sole: a bent knee lifts its foot off the floor (idle poses: up to 8 cm), and the
  // ankle, the foot and the shin's section follow it (ankles 4-8 cm low on such legs before).
  auto sole_of = [&](const Eigen::VectorXd& mine, const Eigen::VectorXd& other) {
    double y = std::numeric_limits<double>::infinity();
    for (int v = 0; v < nv; ++v)
      if (used[size_t(v)] && mine[v] < other[v]) y = std::min(y, U(v, 1));
    return std::isfinite(y) ? y : 0.0;
  };
  const double sole_a = sole_of(dFa, dFb), sole_b = sole_of(dFb, dFa);
  struct LegSections { Contour thigh, knee, shin, lower_thigh, shin_lo, shin_hi; double sole; };
  auto leg_sections = [&](const std::vector<char>& leg, double sole) {
    return LegSections{slice(leg, thigh_y), slice(leg, knee_y),      slice(leg, sole + shin_y),
                       slice(leg, thigh_y - 0.12), slice(leg, sole + 0.12), slice(leg, sole + 0.24), sole};
  };
  // where the thigh's axis (the line through the knee's and the thigh's sections) reaches the hip's
  // height: a flexed hip leans the thigh forward of the joint
  auto hip_on_axis = [&](const Eigen::RowVector3d& thigh, const Eigen::RowVector3d& knee) -> Eigen::RowVector3d {
    return thigh + (thigh - knee) * (hy - thigh_y) / (thigh_y - knee_y);
  };
  const LegSections sec_a = leg_sections(leg_a, sole_a), sec_b = leg_sections(leg_b, sole_b);
  const Contour &shin_a = sec_a.shin, &shin_b = sec_b.shin;
  if (shin_a.length == 0 || shin_b.length == 0) throw AutoAnnotationRefused(kLAnkle, "no cross-section of a shin");
  // Left to right: from hip to hip, each on its thigh's axis (within 1.7 degrees of the truth on
  // T- and A-poses of seeds 41-80, 3 on most idle poses, where legs and arms stand unevenly and the
  // hands' line was up to 32 degrees off); else the hands', else the shins'.
  Eigen::Vector3d lateral = Eigen::Vector3d::Zero();
  if (sec_a.thigh.length > 0 && sec_a.knee.length > 0 && sec_b.thigh.length > 0 && sec_b.knee.length > 0)
    lateral = (hip_on_axis(sec_a.thigh.centroid, sec_a.knee.centroid) - hip_on_axis(sec_b.thigh.centroid, sec_b.knee.centroid)).transpose();
  lateral.y() = 0;
  if (lateral.norm() < 0.05) lateral = (U.row(tip[size_t(iHa)]) - U.row(tip[size_t(iHb)])).transpose(), lateral.y() = 0;
  if (lateral.norm() < 0.15) lateral = (shin_a.centroid - shin_b.centroid).transpose(), lateral.y() = 0;
  if (lateral.norm() < 1e-6) throw AutoAnnotationRefused(kLHip, "no left-right direction: hips, hands and legs coincide");
  lateral.normalize();
  Eigen::Vector3d fwd(-lateral.z(), 0, lateral.x());
  // the feet reach further forward of the shins than back (toes against heels)
  double toes = 0;
  for (int side = 0; side < 2; ++side) {
    const Eigen::VectorXd &mine = side == 0 ? dFa : dFb, &other = side == 0 ? dFb : dFa;
    const Eigen::RowVector3d shin = (side == 0 ? shin_a : shin_b).centroid;
    const double sole = side == 0 ? sole_a : sole_b;
    double ahead = 0, behind = 0;
    for (int v = 0; v < nv; ++v)
      if (used[size_t(v)] && mine[v] < other[v] && U(v, 1) < sole + 0.12) {
        const double p = (U.row(v) - shin).dot(fwd.transpose());
        ahead = std::max(ahead, p), behind = std::max(behind, -p);
      }
    toes += 0.5 * (ahead - behind);
  }
  if (toes < 0) fwd = -fwd, toes = -toes;
  const double c_facing = clamp01(toes / 0.04);
  if (c_facing < opt.min_confidence)
    throw AutoAnnotationRefused(kLFoot, "no facing: the feet reach out from the shins " + std::to_string(int(100 * toes)) +
                                            " cm further to one side than to the other (want 2 cm or more)");
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY(), left = up.cross(fwd).normalized();
  // Canonical coordinates: x = left, y = up, z = front.
  Eigen::Matrix3d R;
  R.col(0) = left, R.col(1) = up, R.col(2) = fwd;
  const Eigen::MatrixXd C = U * R;
  const bool a_is_left_foot = (shin_a.centroid * R)(0) > (shin_b.centroid * R)(0);
  const bool a_is_left_hand = C(tip[size_t(iHa)], 0) > C(tip[size_t(iHb)], 0);
  const Eigen::VectorXd& dLF = a_is_left_foot ? dFa : dFb;
  const Eigen::VectorXd& dRF = a_is_left_foot ? dFb : dFa;
  const Eigen::VectorXd& dLH = a_is_left_hand ? dHa : dHb;
  const Eigen::VectorXd& dRH = a_is_left_hand ? dHb : dHa;
  const int tipLF = tip[size_t(a_is_left_foot ? iFa : iFb)], tipRF = tip[size_t(a_is_left_foot ? iFb : iFa)];

  AutoAnnotationTrace dummy;
  AutoAnnotationTrace& tr = opt.trace ? *opt.trace : dummy;
  { auto ex = tr.extremities; tr = AutoAnnotationTrace{}; tr.extremities = ex; }
  tr.origin = origin, tr.scale = s, tr.rotation = R;
  auto note = [&](const std::string& name, double v) { tr.values.emplace_back(name, v); };
  note("crotch_y", crotch_y);
  note("toes_forward", toes);
  AutoAnnotation out;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(kNumKeypoints, 3);  // canonical frame
  std::array<double, kNumKeypoints> conf;
  conf.fill(c_ext);

  // --- 3. legs.
  for (int side = 0; side < 2; ++side) {
    const LegSections& sec = (side == 0) == a_is_left_foot ? sec_a : sec_b;
    const int toe = side == 0 ? tipLF : tipRF;
    const Eigen::RowVector3d thigh = sec.thigh.centroid * R, knee = sec.knee.centroid * R, shin = sec.shin.centroid * R;
    if (sec.thigh.length == 0) throw AutoAnnotationRefused(kLHip + side, "no cross-section of the thigh below the crotch");
    note(side == 0 ? "left_thigh_r" : "right_thigh_r", sec.thigh.length / (2 * M_PI));
    if (sec.knee.length == 0) throw AutoAnnotationRefused(kLKnee + side, "no cross-section of the leg at knee height");
    J.row(kLKnee + side) << knee.x(), knee_y, knee.z();
    J.row(kLHip + side) << thigh.x(), hy, hip_on_axis(thigh, knee).z();
    // ankle on the line knee -> shin, at the ankle's height
    const Eigen::RowVector3d k3 = J.row(kLKnee + side), s3(shin.x(), sec.sole + shin_y, shin.z());
    const double t = (sec.sole + ankle_y - knee_y) / (sec.sole + shin_y - knee_y);
    J.row(kLAnkle + side) = k3 + t * (s3 - k3);
    // a bent knee: towards where the shin's axis and the thigh's meet
    if (sec.lower_thigh.length > 0 && sec.shin_lo.length > 0 && sec.shin_hi.length > 0)
      J.row(kLKnee + side) = toward_bend(k3, sec.shin_lo.centroid * R, sec.shin_hi.centroid * R, sec.lower_thigh.centroid * R, thigh,
                                         kBentKnee, kKneeReach, kKneeShare);
    // foot: 62% of the way from the ankle to the toes' front, low in the foot
    double front = C(toe, 2);
    for (int v = 0; v < nv; ++v)
      if ((side == 0 ? dLF[v] < dRF[v] : dRF[v] < dLF[v]) && C(v, 1) < sec.sole + 0.1) front = std::max(front, C(v, 2));
    Eigen::RowVector3d foot = J.row(kLAnkle + side);
    foot.z() += 0.62 * (front - foot.z());
    foot.y() = sec.sole + 0.029;
    J.row(kLFoot + side) = foot;
    for (int k : {kLHip, kLKnee, kLAnkle, kLFoot}) conf[size_t(k + side)] = std::min({c_ext, c_crotch, c_facing});
  }
  J.row(kPelvis) = 0.5 * (J.row(kLHip) + J.row(kRHip));
  J(kPelvis, 1) = hy + 0.051;
  conf[kPelvis] = std::min(c_ext, c_crotch);

  // the trunk: faces above the crotch and away from the hands (the slices of steps 4 and 5)
  const Eigen::VectorXd Yc = C.col(1);
  const std::vector<char> trunk = face_mask(F, [&](int v) { return Yc[v] > crotch_y && off_hands(v); });

  // --- 4. arms: rings at distance t from the finger tip.
  double sh_y = 0;
  std::array<double, 2> c_arm{}, upper_arm{};  // upper_arm: shoulder to elbow
  for (int side = 0; side < 2; ++side) {
    const Eigen::VectorXd& d = side == 0 ? dLH : dRH;
    const double step = 0.01;
    std::vector<Contour> ring;
    for (double t = step; t < 1.2; t += step) {
      Contour c = contour_centroid(U, F, d, t);
      c.centroid = c.centroid * R;
      ring.push_back(c);
    }
    auto at = [&](double t) {
      const double u = std::clamp(t / step - 1, 0.0, double(ring.size() - 1));
      const size_t i = std::min(size_t(u), ring.size() - 2);
      const double w = u - double(i);
      return Eigen::RowVector3d((1 - w) * ring[i].centroid + w * ring[i + 1].centroid);
    };
    // the forearm's ring length, then the first t where the ring is much longer: the armpit
    // the wrist: a hand's length back from the hand's far end, on the forearm's line (the
    // forearm rings at 0.2-0.35 m from the tip); then the ring nearest to it
    const Eigen::RowVector3d f0 = at(0.2), f1 = at(0.35);
    if (!((f0 - f1).norm() > 0.02)) throw AutoAnnotationRefused(kLWrist + side, "no forearm: the rings from the finger tip do not advance");
    const Eigen::RowVector3d fdir = (f0 - f1).normalized();
    double reach = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < nv; ++v)
      if (d[v] < 0.3) reach = std::max(reach, (C.row(v) - f0).dot(fdir));
    const Eigen::RowVector3d wrist = f0 + (reach - kHandLength) * fdir;
    double t_w = step;
    for (size_t i = 0; i < ring.size() && step * double(i + 1) < 0.5; ++i)
      if ((ring[i].centroid - wrist).norm() < (at(t_w) - wrist).norm()) t_w = step * double(i + 1);
    note(side == 0 ? "left_wrist_t" : "right_wrist_t", t_w);
    std::vector<double> fore;
    for (size_t i = 0; i < ring.size(); ++i) {
      const double t = step * double(i + 1);
      if (t >= t_w && t <= t_w + 0.2) fore.push_back(ring[i].length);
    }
    std::sort(fore.begin(), fore.end());
    const double l_fore = fore.empty() ? 0 : fore[fore.size() / 2];
    double t_pit = -1;
    for (size_t i = 0; i < ring.size(); ++i) {
      const double t = step * double(i + 1);
      if (t > t_w + 0.15 && ring[i].length > kRingJump * l_fore) { t_pit = t; break; }
    }
    c_arm[size_t(side)] = t_pit > 0 ? 1.0 : 0.0;
    note(side == 0 ? "left_armpit_t" : "right_armpit_t", t_pit);
    note(side == 0 ? "left_forearm_ring" : "right_forearm_ring", l_fore);
    for (const Contour& c : ring) tr.arm_axis[size_t(side)].push_back(c.centroid);
    if (t_pit < 0) throw AutoAnnotationRefused(kLShoulder + side, "the arm never meets the trunk (no armpit along it)");
    // the shoulder: where a level arm's axis (a T- or A-pose) lies kShoulderOut + kShoulderOfChest x
    // the chest's half-width (12 cm below) out from the midline; else 2.5 cm inside the armpit ring
    const double t_ring = t_pit - 0.025;
    double t_sh = t_ring;
    const Eigen::RowVector3d pit = at(t_pit), out = at(t_pit - kShoulderSearch);
    if (std::abs(pit.x() - out.x()) > kLevelArm * std::abs(pit.y() - out.y())) {
      const Contour chest = trunk_section(C, F, Yc, pit.y() - 0.12, trunk);
      const double want = J(kPelvis, 0) + (side == 0 ? 1 : -1) * (kShoulderOut + kShoulderOfChest * 0.5 * (chest.hi.x() - chest.lo.x()));
      if (chest.length > 0)
        for (double t = t_pit - kShoulderSearch; t <= t_pit + 1e-9; t += step)
          if (std::abs(at(t).x() - want) < std::abs(at(t_sh).x() - want)) t_sh = t;
    }
    note(side == 0 ? "left_shoulder_t" : "right_shoulder_t", t_sh);
    J.row(kLWrist + side) = wrist;
    J.row(kLShoulder + side) = at(t_sh);
    const Eigen::RowVector3d upper_axis = at(t_pit - 0.05) - at(t_pit - 0.20);
    const double hang = std::max(0.0, upper_axis.y() / std::max(upper_axis.norm(), 1e-9));
    J(kLShoulder + side, 1) = at(t_ring).y() + 0.011 + kShoulderHang * hang;  // the joint above the arm's axis
    // and below the shoulder's top: the two estimates' errors run opposite ways (the mean of both)
    const double top = surface_above(C, F, J.row(kLShoulder + side));
    if (top - J(kLShoulder + side, 1) < kShoulderTopReach)
      J(kLShoulder + side, 1) = 0.5 * (J(kLShoulder + side, 1) + top - (kShoulderTop - kShoulderTopHang * hang));
    note(side == 0 ? "left_shoulder_top" : "right_shoulder_top", top);
    note(side == 0 ? "left_axis_y" : "right_axis_y", at(t_ring).y());
    note(side == 0 ? "left_hang" : "right_hang", hang);
    J.row(kLElbow + side) = elbow_at_bend(at, t_w, t_sh);
    // An arm hanging against the trunk, or bent across it, meets it near the hand: the rings then
    // find the armpit early and shoulder, elbow and wrist run together (upper arms found in idle
    // poses: 15-33 cm where the annotation held, 8-12 cm where it did not; T-poses 22-30 cm).
    const double upper = upper_arm[size_t(side)] = (J.row(kLShoulder + side) - J.row(kLElbow + side)).norm();
    c_arm[size_t(side)] = std::min(c_arm[size_t(side)], clamp01((upper - kShortUpperArm) / 0.035 + 0.5));
    if (c_arm[size_t(side)] < opt.min_confidence)
      throw AutoAnnotationRefused(kLElbow + side, "the upper arm found is " + std::to_string(int(std::lround(100 * upper))) +
                                                      " cm long at 1.7 m (shoulder to elbow; want " +
                                                      std::to_string(int(std::lround(100 * kShortUpperArm))) +
                                                      " cm or more): the arm meets the trunk near the hand, as one hanging against it");
    sh_y += 0.5 * J(kLShoulder + side, 1);
    for (int k : {kLShoulder, kLElbow, kLWrist}) conf[size_t(k + side)] = std::min({c_ext, c_facing, c_arm[size_t(side)]});
  }

  // --- 5. trunk: slices with arms and legs masked out.
  const double pelvis_y = J(kPelvis, 1);
  if (!(sh_y > pelvis_y + 0.15)) throw AutoAnnotationRefused(kSpine3, "the shoulders are not above the pelvis");
  const double neck_y = pelvis_y + (sh_y - pelvis_y) / 0.9;
  double waist = 0;  // spine1's section's width (set first)
  auto trunk_at = [&](double y, int k, double behind = kSpineBehind) {
    const Contour c = trunk_section(C, F, Yc, y, trunk);
    if (c.length == 0) throw AutoAnnotationRefused(k, "no cross-section of the trunk at its height");
    const double depth = c.hi.z() - c.lo.z();
    if (k == kSpine1) waist = c.hi.x() - c.lo.x();
    if (k == kSpine1 || k == kSpine2) {
      const std::string name = keypoint_names()[size_t(k)];
      note(name + "_back", c.lo.z()), note(name + "_depth", depth), note(name + "_width", c.hi.x() - c.lo.x());
    }
    const double z = k == kSpine1   ? c.lo.z() + kLowerSpineDepth * depth + kLowerSpineWidth * waist
                     : k == kSpine2 ? c.lo.z() + kSpine2Depth * depth + kSpine2Waist * waist
                                    : c.centroid.z() - behind;
    return Eigen::RowVector3d(c.centroid.x(), y, z);
  };
  const double frac[3] = {0.26, 0.5, 0.74};
  const int spine[3] = {kSpine1, kSpine2, kSpine3};
  for (int i = 0; i < 3; ++i) J.row(spine[i]) = trunk_at(pelvis_y + frac[i] * (neck_y - pelvis_y), spine[i]);
  // spine3's slice runs near the armpits, where a hanging arm can join the trunk's loop on one side
  // and pull the centroid sideways: its x is spine2's
  J(kSpine3, 0) = J(kSpine2, 0);
  // neck and head behind their slices' centres by their mean offsets on the tuning bodies; the
  // neck's slice takes in the roots of the shoulders unevenly, so its x is the head's
  J.row(kHead) = trunk_at(neck_y + 0.101, kHead, 0.013);
  J.row(kNeck) = trunk_at(neck_y, kNeck, 0.002);
  J(kNeck, 0) = J(kHead, 0);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1 : -1;
    J.row(kLCollar + side) << J(kNeck, 0) + sx * 0.0595, sh_y + 0.017, J(kLShoulder + side, 2);
  }
  const double c_trunk = std::min({c_ext, c_crotch, c_arm[0], c_arm[1]});
  for (int k : {kSpine1, kSpine2, kSpine3, kNeck, kHead, kLCollar, kRCollar}) conf[size_t(k)] = c_trunk;
  // The two upper arms are about as long: a ring walk that lost one arm (a forearm held forward)
  // finds it short, though not below kShortUpperArm (idle poses of seeds 41-80: where the
  // annotation held the shorter at 0.83-0.99 of the other, where it did not 0.25-0.39).
  const int shorter = upper_arm[0] < upper_arm[1] ? 0 : 1;
  const double shorter_cm = 100 * upper_arm[size_t(shorter)], longer_cm = 100 * upper_arm[size_t(1 - shorter)];
  const double c_sym = clamp01((shorter_cm / longer_cm - kArmSymmetry) / 0.2 + 0.5);
  for (int k : {kLShoulder, kLElbow, kLWrist}) conf[size_t(k + shorter)] = std::min(conf[size_t(k + shorter)], c_sym);
  if (c_sym < opt.min_confidence)
    throw AutoAnnotationRefused(kLElbow + shorter, "the upper arm found is " + std::to_string(int(std::lround(shorter_cm))) +
                                                       " cm long at 1.7 m, the other " + std::to_string(int(std::lround(longer_cm))) +
                                                       " cm: the rings from the finger tip lost this arm before its shoulder");

  // --- back to mesh coordinates; the keypoint faces.
  tr.joints = J;
  out.joints = (J * R.transpose() / s).rowwise() + origin;
  out.confidence = conf;
  out.facing = fwd, out.left = left;
  for (int k = 0; k < kNumKeypoints; ++k)
    if (conf[size_t(k)] < opt.min_confidence) throw AutoAnnotationRefused(k, "confidence " + std::to_string(conf[size_t(k)]) + " below the threshold");
  out.annotation = annotation_from_joints(V, F, out.joints, depth_radii(V, out.joints, opt.radius_scale, 1e-6 * height, used));
  out.sensitivity = keypoint_sensitivity(V, F, out.joints, opt.radius_scale, 1e-6 * height, 0.01 * height / kHeight, used);
  return out;
}

}  // namespace auto_annotation_detail

}  // namespace smf
