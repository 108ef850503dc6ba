// annotate: build a keypoint annotation (22 face sets) for a mesh, from hand-placed joints or
// automatically for a standing humanoid.
//
//   annotate <mesh.md2|mesh.obj> <joints.json> <annotation.json> [--radius R]
//   annotate --auto <mesh.md2|mesh.obj> <annotation.json> [--png check.png] [--against exact.json]
//   annotate --from <source mesh> <source.json> <target mesh> <target.json> [--png check.png] [--against exact.json]
//            [--min-confidence C] [--carry-faces]
//
// joints.json gives all 22 keypoints, each as [x, y, z] or {"position": [x, y, z], "radius": r},
// in the mesh's coordinates as smf loads it (MD2: frame 0, Y up, scaled to 1.7 m; OBJ: the file's).
// Each keypoint gets the faces whose centroid lies within its radius (default R = 0.06) of its
// joint, at least the nearest one (annotation_from_joints). The program prints, per keypoint, the
// face count and how far the resulting keypoint (mean face centroid) lies from the joint, so the
// joints and radii can be adjusted until every keypoint sits where it should. An MD2 mesh brings its
// animation: of each keypoint's faces only those that move with it over all frames stay
// (coherent_annotation: legs pressed together at rest fall within one radius and part in a run).
//
// --auto finds the joints from the geometry alone (auto_annotate_humanoid: a standing humanoid in
// T- or A-pose, Y up, facing anywhere about Y) and prints each keypoint's confidence and how far its
// faces' centroid moves per cm its joint moves (those moving 3 cm or more are named: check them in
// the PNG, their keypoints err most when the joint found lies a little off); a mesh it
// cannot read as a humanoid is refused (exit 1) with the keypoint that failed, and nothing is
// written. --png writes front and side views with the keypoints named (left ones blue, right
// ones orange) and their faces green and yellow, to check at a glance; --against prints each keypoint's distance to another
// annotation's (cm, the mesh scaled to 1.7 m tall) and their mean and worst, and draws it in the
// PNG: a black line from each keypoint to the other's, which ends in a cross. What --auto leaves out
// of the body it reads (wings, hair, a hat floating apart; a branch of long hair) is printed and
// drawn red.
//
// --from propagates an annotated source's keypoints to a target of the same kind (human to human,
// quadruped to quadruped; any build, tessellation, genus or detached parts; transfer_annotation;
// a humanoid target's limbs read as --auto reads them, so a T-pose source meets arms that hang):
// it prints each keypoint's confidence, refuses (exit 1, nothing written) a target it cannot
// match, naming the keypoint, and takes --png and --against as --auto does. Where --auto reads both
// meshes, a keypoint whose source faces are a ball of the radius rule (the generated characters',
// --auto's, --from's own) is placed by the source's joint carried onto the target's reading;
// --carry-faces carries every keypoint's faces as they land instead.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "smf/data/keypoints/annotation_transfer.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/io/file_extension.hpp"
#include "smf/data/formats/preview.hpp"
#include "smf/data/formats/read_mesh.hpp"
#include "smf/geom/read_obj.hpp"

namespace {

// Front and side views (preview.hpp's sheet), the keypoints named beside their dots in the front view.
// With a reference (#Q = 22 rows, or empty) each keypoint is joined to the reference's by a black
// line ending in a small black cross, in both views: what --against measures, drawn.
// The keypoints' faces are drawn green and yellow (a keypoint's other than its parent's, so that
// patches which meet are told apart), faces left out of the body (`left_out`) red, the rest shaded.
void write_check_png(const std::string& path, const smf::Mesh& mesh, const smf::KeypointAnnotation& a, const Eigen::MatrixXd& P,
                     const Eigen::MatrixXd& Q, const std::vector<int>& left_out, const std::string& title) {
  using namespace smf::png_plot_detail;
  smf::PreviewOptions opt;
  opt.cell = 560;
  opt.title = title;
  opt.labels = {std::string("front and side; green, yellow: keypoint faces") + (Q.size() ? "; black: the reference" : "") +
                (left_out.empty() ? "" : "; red: left out")};
  Eigen::VectorXd heat = Eigen::VectorXd::Constant(mesh.F.rows(), std::nan(""));  // on the heat ramp: 0 green, 0.45 yellow, 1 red
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    int depth = 0;  // ancestors up to the pelvis
    for (int j = smf::keypoint_parents()[size_t(k)]; j >= 0; j = smf::keypoint_parents()[size_t(j)]) ++depth;
    for (int f : a.faces[size_t(k)]) heat[f] = depth % 2 ? 0.45 : 0.0;
  }
  for (int f : left_out) heat[f] = 1;
  opt.face_heat = {heat};
  opt.error_max = 1;
  Canvas c = smf::preview_canvas(mesh.F, {mesh.V}, {0}, {P}, opt);
  const smf::PreviewProjection at({mesh.V}, opt);
  auto project = [&](const Eigen::RowVector3d& p, int view, int& x, int& y) {  // front: view 0, side: view 1
    const Eigen::Vector3d q = at(p, 0, view);
    x = int(q.x()), y = int(q.y());
  };
  for (int k = 0; k < smf::kNumKeypoints && Q.size(); ++k)
    for (int view = 0; view < 2; ++view) {
      int x, y, qx, qy;
      project(P.row(k), view, x, y), project(Q.row(k), view, qx, qy);
      c.line(x, y, qx, qy, kBlack);
      c.line(qx - 3, qy - 3, qx + 3, qy + 3, kBlack), c.line(qx - 3, qy + 3, qx + 3, qy - 3, kBlack);
    }
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    const std::string& name = smf::keypoint_names()[size_t(k)];
    const bool left = name.rfind("left_", 0) == 0, right = name.rfind("right_", 0) == 0;
    int x, y;
    project(P.row(k), 0, x, y);
    const std::string label = left ? name.substr(5) : right ? name.substr(6) : name;
    // the character's left is the image's right: its labels go on that side
    const int tx = left ? x + 5 : right ? x - 5 - text_width(label, 1) : x + 5;
    c.text(tx, y - 3, label, left ? kFirstSeries : right ? kFirstSeries + 1 : kBlack, 1);
  }
  smf::write_file_atomic(path, [&](std::ostream& out) { write_png(out, c, smf::preview_palette()); });
}

// A keypoint whose faces' centroid moves this far per cm its joint moves is named for a check: on
// A-poses of seeds 41-80 such keypoints held 16 of the 19 errors over 4 cm (eval/probes/sensitivity.cpp).
constexpr double kFragile = 3;

// Prints each keypoint's confidence, faces and position (and, when given, how far its faces' centroid
// moves per cm its joint moves, and its error against `against`), writes the annotation and the
// check sheet.
int report(const smf::Mesh& mesh, const std::string& mesh_path, const smf::KeypointAnnotation& annotation,
           const std::array<double, smf::kNumKeypoints>& confidence, const std::vector<int>& left_out, const std::string& out,
           const std::string& png, const std::string& against, const std::string& title,
           const std::array<double, smf::kNumKeypoints>* sensitivity = nullptr) {
  const Eigen::MatrixXd P = smf::keypoint_positions(mesh, annotation);
  Eigen::MatrixXd Q;
  const double height = smf::mesh_height(mesh.V);
  if (!against.empty()) Q = smf::keypoint_positions(mesh, smf::read_keypoint_annotation(against, mesh.num_faces()));
  double sum = 0, worst = 0;
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    std::cout << std::setw(16) << smf::keypoint_names()[size_t(k)] << "  confidence " << std::setprecision(2)
              << confidence[size_t(k)] << "  faces " << std::setw(3) << annotation.faces[size_t(k)].size() << std::setprecision(3)
              << "  keypoint (" << P(k, 0) << ", " << P(k, 1) << ", " << P(k, 2) << ")";
    if (sensitivity) std::cout << "  moves " << std::setprecision(1) << (*sensitivity)[size_t(k)] << std::setprecision(3);
    if (Q.size()) {
      const double e = 100 * 1.7 / height * (P.row(k) - Q.row(k)).norm();
      sum += e, worst = std::max(worst, e);
      std::cout << "  error_cm " << std::setprecision(2) << e;
    }
    std::cout << "\n";
  }
  if (sensitivity) {
    std::vector<int> fragile;  // most sensitive first
    for (int k = 0; k < smf::kNumKeypoints; ++k)
      if ((*sensitivity)[size_t(k)] >= kFragile) fragile.push_back(k);
    std::sort(fragile.begin(), fragile.end(), [&](int a, int b) { return (*sensitivity)[size_t(a)] > (*sensitivity)[size_t(b)]; });
    if (!fragile.empty()) {
      std::cout << "check in the PNG, most sensitive first:" << std::setprecision(1);
      for (int k : fragile) std::cout << " " << smf::keypoint_names()[size_t(k)] << " (" << (*sensitivity)[size_t(k)] << ")";
      std::cout << ": their faces' centroid moves " << kFragile << " cm or more per cm their joint moves, so a joint found a little off moves the keypoint far\n"
                << std::setprecision(3);
    }
  }
  if (Q.size())
    std::cout << std::setprecision(2) << "error against " << against << " (cm at 1.7 m): mean " << sum / smf::kNumKeypoints
              << " worst " << worst << "\n";
  smf::write_keypoint_annotation(out, annotation);
  std::cout << "wrote " << out << "\n";
  if (!png.empty()) {
    write_check_png(png, mesh, annotation, P, Q, left_out, title + " " + std::filesystem::path(mesh_path).filename().string());
    std::cout << "wrote " << png << "\n";
  }
  return 0;
}

int run_auto(const std::string& mesh_path, const std::string& out, const std::string& png, const std::string& against) {
  const smf::Mesh mesh = smf::read_mesh(mesh_path);
  smf::AutoAnnotation a;
  try {
    a = smf::auto_annotate_humanoid(mesh.V, mesh.F);
  } catch (const smf::AutoAnnotationRefused& e) {
    std::cerr << "annotate: " << mesh_path << ": " << e.what() << "; nothing written\n";
    return 1;
  } catch (const std::invalid_argument& e) {  // a mesh too small or flat to read: say which
    std::cerr << "annotate: " << mesh_path << ": " << e.what() << "; nothing written\n";
    return 1;
  }
  std::cout << std::fixed << std::setprecision(3) << mesh.num_faces() << " faces, facing (" << a.facing.x() << ", "
            << a.facing.y() << ", " << a.facing.z() << ")\n";
  if (!a.left_out.empty())
    std::cout << a.left_out.size() << " faces left out of the body (parts apart from it: wings, hair, a hat; or a branch such as long hair)\n";
  return report(mesh, mesh_path, a.annotation, a.confidence, a.left_out, out, png, against, "annotate --auto", &a.sensitivity);
}

int run_from(const std::vector<std::string>& files, const std::string& png, const std::string& against, double min_confidence,
             bool carry_faces) {
  const smf::Mesh source = smf::read_mesh(files[0]), target = smf::read_mesh(files[2]);
  const smf::KeypointAnnotation sa = smf::read_keypoint_annotation(files[1], source.num_faces());
  smf::AnnotationTransferOptions opt;
  opt.source_name = files[0], opt.target_name = files[2];
  opt.min_confidence = min_confidence;
  opt.carry_joints = !carry_faces;
  smf::AnnotationTransfer t;
  try {
    t = smf::transfer_annotation(source.V, source.F, sa, target.V, target.F, opt);
  } catch (const smf::AnnotationTransferRefused& e) {
    std::cerr << "annotate: " << files[2] << ": " << e.what() << "; nothing written\n";
    return 1;
  }
  std::cout << std::fixed << std::setprecision(1) << target.num_faces() << " faces, source turned " << t.heading_degrees
            << " degrees about Y, surfaces fitted within " << t.fit_cm << " cm (mean, at 1.7 m)\n";
  if (t.limbs_turned_degrees > 0)
    std::cout << "the source's limbs turned onto the target's (read as --auto reads it) by up to " << t.limbs_turned_degrees << " degrees\n";
  if (!t.limbs_not_read.empty())  // a fit without it may miss limbs posed otherwise than the source's
    std::cout << "the source's limbs kept as they are, the target's not read (" << t.limbs_not_read << ")\n";
  const long by_joint = std::count(t.by_joint.begin(), t.by_joint.end(), true);
  if (by_joint > 0)
    std::cout << by_joint << " of 22 keypoints placed by the source's joints, carried onto the target's as --auto reads both"
              << (by_joint < 22 ? " (the others' source faces are no ball of the radius rule: carried as they land)" : "") << "\n";
  if (!t.joints_not_read.empty()) std::cout << "the source's faces carried as they land, the source not read (" << t.joints_not_read << ")\n";
  return report(target, files[2], t.annotation, t.confidence, {}, files[3], png, against, "annotate --from");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  bool automatic = false, from = false, carry_faces = false;
  double default_radius = 0.06, min_confidence = 0.5;
  std::string png, against;
  CLI::App app{"Builds a keypoint annotation (22 face sets) for a mesh, from hand-placed joints, automatically for a standing humanoid, "
               "or propagated from an annotated mesh of the same kind.",
               "annotate"};
  app.add_option("FILES", files,
                 "MESH JOINTS.json ANNOTATION.json; with --auto MESH ANNOTATION.json; with --from SOURCE_MESH SOURCE.json TARGET_MESH "
                 "TARGET.json (MESH: .obj, .md2, or any format assimp reads: .fbx, .gltf, .glb, .dae, .x, ...)")
      ->required();
  app.add_flag("--auto", automatic, "find the joints from the geometry (a standing humanoid); refuses what it cannot read as one");
  app.add_flag("--from", from, "propagate an annotated source's keypoints to a target of the same kind; refuses what it cannot match");
  auto* min_conf = app.add_option("--min-confidence", min_confidence, "with --from: refuse when a keypoint's confidence is below this (0: never)")
      ->check(CLI::Range(0.0, 1.0));
  auto* radius = app.add_option("--radius", default_radius, "default radius of a joint's faces")->check(smf_examples::positive());
  auto* faces_flag = app.add_flag("--carry-faces", carry_faces,
                                  "with --from: carry the source's keypoint faces as they land, never its joints onto --auto's reading");
  app.add_option("--png", png, "with --auto or --from: front and side views with the keypoints named");
  app.add_option("--against", against, "with --auto or --from: each keypoint's distance to this annotation's (cm at 1.7 m)");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  if (automatic && from) {
    std::cerr << "annotate: --auto and --from exclude each other\n";
    return 2;
  }
  const size_t want = automatic ? 2u : from ? 4u : 3u;
  if (files.size() != want) {
    std::cerr << "annotate: "
              << (automatic ? "--auto takes MESH ANNOTATION.json"
                  : from    ? "--from takes SOURCE_MESH SOURCE.json TARGET_MESH TARGET.json"
                            : "give MESH JOINTS.json ANNOTATION.json")
              << ", got " << files.size() << " files\n(annotate --help lists the options)\n";
    return 2;
  }
  if (!automatic && !from && (!png.empty() || !against.empty())) {
    std::cerr << "annotate: --png and --against go with --auto or --from\n";
    return 2;
  }
  if (!from && (min_conf->count() > 0 || faces_flag->count() > 0)) {
    std::cerr << "annotate: --min-confidence and --carry-faces go with --from\n";
    return 2;
  }
  if ((automatic || from) && radius->count() > 0) {
    std::cerr << "annotate: --radius goes with hand-placed joints, not --auto or --from\n";
    return 2;
  }
  if (automatic || from) {
    try {
      return automatic ? run_auto(files[0], files[1], png, against) : run_from(files, png, against, min_confidence, carry_faces);
    } catch (const std::exception& e) {
      smf_examples::print_error("annotate", e);
      return 1;
    }
  }
  try {
    // an MD2 is read once: its first frame is the mesh, its frames keep the annotation coherent
    const bool is_md2 = smf::file_extension(files[0]) == ".md2";  // as read_mesh tells them
    const smf::Md2Model md2 = is_md2 ? smf::read_md2(files[0]) : smf::Md2Model{};
    const smf::Mesh mesh = is_md2 ? md2.rest() : smf::read_mesh(files[0]);
    const smf::KeypointJoints kj = smf::read_keypoint_joints(files[1], default_radius);
    const Eigen::MatrixXd& joints = kj.positions;
    smf::KeypointAnnotation a = smf::annotation_from_joints(mesh.V, mesh.F, joints, kj.radii);
    if (is_md2) {
      const smf::KeypointAnnotation coherent = smf::coherent_annotation(a, joints, md2.frames, md2.F);
      size_t dropped = 0;
      for (int k = 0; k < smf::kNumKeypoints; ++k) dropped += a.faces[size_t(k)].size() - coherent.faces[size_t(k)].size();
      std::cout << dropped << " faces dropped that part from their keypoint over the " << md2.num_frames() << " frames\n";
      a = coherent;
    }
    const Eigen::MatrixXd P = smf::keypoint_positions(mesh, a);
    std::cout << std::fixed << std::setprecision(3) << mesh.num_faces() << " faces\n";
    for (int k = 0; k < smf::kNumKeypoints; ++k)
      std::cout << std::setw(16) << smf::keypoint_names()[size_t(k)] << "  faces " << std::setw(3) << a.faces[size_t(k)].size()
                << "  keypoint (" << P(k, 0) << ", " << P(k, 1) << ", " << P(k, 2) << ")  off by "
                << (P.row(k) - joints.row(k)).norm() << "\n";
    smf::write_keypoint_annotation(files[2], a);
    std::cout << "wrote " << files[2] << "\n";
  } catch (const std::exception& e) {
    smf_examples::print_error("annotate", e);
    return 1;
  }
  return 0;
}
