// annotate: build a keypoint annotation (22 face sets) for a mesh, from hand-placed joints or
// automatically for a standing humanoid.
//
//   annotate <mesh.md2|mesh.obj> <joints.json> <annotation.json> [--radius R]
//   annotate --auto <mesh.md2|mesh.obj> <annotation.json> [--png check.png] [--against exact.json]
//
// joints.json gives all 22 keypoints, each as [x, y, z] or {"position": [x, y, z], "radius": r},
// in the mesh's coordinates as smf loads it (MD2: frame 0, Y up, scaled to 1.7 m; OBJ: the file's).
// Each keypoint gets the faces whose centroid lies within its radius (default R = 0.06) of its
// joint, at least the nearest one (annotation_from_joints). The program prints, per keypoint, the
// face count and how far the resulting keypoint (mean face centroid) lies from the joint, so the
// joints and radii can be adjusted until every keypoint sits where it should.
//
// --auto finds the joints from the geometry alone (auto_annotate_humanoid: a standing humanoid in
// T- or A-pose, Y up, facing anywhere about Y) and prints each keypoint's confidence; a mesh it
// cannot read as a humanoid is refused (exit 1) with the keypoint that failed, and nothing is
// written. --png writes front and side views with the keypoints named (left ones blue, right
// ones orange) to check at a glance; --against prints each keypoint's distance to another
// annotation's (cm, the mesh scaled to 1.7 m tall) and their mean and worst.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "smf/data/auto_annotation.hpp"
#include "smf/data/keypoint_annotation.hpp"
#include "smf/data/md2.hpp"
#include "smf/data/preview.hpp"
#include "smf/data/read_mesh.hpp"
#include "smf/geom/read_obj.hpp"

namespace {

// Front and side views (preview.hpp's sheet), the keypoints named beside their dots in the front view.
void write_check_png(const std::string& path, const smf::Mesh& mesh, const Eigen::MatrixXd& P, const std::string& title) {
  using namespace smf::png_plot_detail;
  smf::PreviewOptions opt;
  opt.cell = 560;
  opt.title = title;
  opt.labels = {"front and side"};
  Canvas c = smf::preview_canvas(mesh.F, {mesh.V}, {0}, {P}, opt);
  // preview_canvas's projection of the front view
  const Eigen::RowVector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff(), mid = 0.5 * (lo + hi);
  const double scale = 0.9 * opt.cell / std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), 1e-9});
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    const std::string& name = smf::keypoint_names()[size_t(k)];
    const bool left = name.rfind("left_", 0) == 0, right = name.rfind("right_", 0) == 0;
    const int x = int(0.5 * opt.cell + scale * (P(k, 0) - mid.x())), y = int(30 + 0.5 * opt.cell - scale * (P(k, 1) - mid.y()));
    const std::string label = left ? name.substr(5) : right ? name.substr(6) : name;
    // the character's left is the image's right: its labels go on that side
    const int tx = left ? x + 5 : right ? x - 5 - text_width(label, 1) : x + 5;
    c.text(tx, y - 3, label, left ? kFirstSeries : right ? kFirstSeries + 1 : kBlack, 1);
  }
  smf::write_file_atomic(path, [&](std::ostream& out) { write_png(out, c, smf::preview_palette()); });
}

int run_auto(const std::string& mesh_path, const std::string& out, const std::string& png, const std::string& against) {
  const smf::Mesh mesh = smf::read_mesh(mesh_path);
  smf::AutoAnnotation a;
  try {
    a = smf::auto_annotate_humanoid(mesh.V, mesh.F);
  } catch (const smf::AutoAnnotationRefused& e) {
    std::cerr << "annotate: " << mesh_path << ": " << e.what() << "; nothing written\n";
    return 1;
  }
  const Eigen::MatrixXd P = smf::keypoint_positions(mesh, a.annotation);
  Eigen::MatrixXd Q;
  const double height = smf::mesh_height(mesh.V);
  if (!against.empty()) Q = smf::keypoint_positions(mesh, smf::read_keypoint_annotation(against, mesh.num_faces()));
  std::cout << std::fixed << std::setprecision(3) << mesh.num_faces() << " faces, facing (" << a.facing.x() << ", "
            << a.facing.y() << ", " << a.facing.z() << ")\n";
  double sum = 0, worst = 0;
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    std::cout << std::setw(16) << smf::keypoint_names()[size_t(k)] << "  confidence " << std::setprecision(2)
              << a.confidence[size_t(k)] << "  faces " << std::setw(3) << a.annotation.faces[size_t(k)].size() << std::setprecision(3)
              << "  keypoint (" << P(k, 0) << ", " << P(k, 1) << ", " << P(k, 2) << ")";
    if (Q.size()) {
      const double e = 100 * 1.7 / height * (P.row(k) - Q.row(k)).norm();
      sum += e, worst = std::max(worst, e);
      std::cout << "  error_cm " << std::setprecision(2) << e;
    }
    std::cout << "\n";
  }
  if (Q.size())
    std::cout << std::setprecision(2) << "error against " << against << " (cm at 1.7 m): mean " << sum / smf::kNumKeypoints
              << " worst " << worst << "\n";
  smf::write_keypoint_annotation(out, a.annotation);
  std::cout << "wrote " << out << "\n";
  if (!png.empty()) {
    write_check_png(png, mesh, P, "annotate --auto " + std::filesystem::path(mesh_path).filename().string());
    std::cout << "wrote " << png << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  bool automatic = false;
  double default_radius = 0.06;
  std::string png, against;
  CLI::App app{"Builds a keypoint annotation (22 face sets) for a mesh, from hand-placed joints or automatically for a standing humanoid.",
               "annotate"};
  app.add_option("FILES", files, "MESH JOINTS.json ANNOTATION.json, or with --auto MESH ANNOTATION.json (MESH: .obj or .md2)")->required();
  app.add_flag("--auto", automatic, "find the joints from the geometry (a standing humanoid); refuses what it cannot read as one");
  auto* radius = app.add_option("--radius", default_radius, "default radius of a joint's faces")->check(smf_examples::positive());
  app.add_option("--png", png, "with --auto: front and side views with the keypoints named");
  app.add_option("--against", against, "with --auto: each keypoint's distance to this annotation's (cm at 1.7 m)");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  if (files.size() != (automatic ? 2u : 3u)) {
    std::cerr << "annotate: " << (automatic ? "--auto takes MESH ANNOTATION.json" : "give MESH JOINTS.json ANNOTATION.json") << ", got "
              << files.size() << " files\n(annotate --help lists the options)\n";
    return 2;
  }
  if (!automatic && (!png.empty() || !against.empty())) {
    std::cerr << "annotate: --png and --against go with --auto\n";
    return 2;
  }
  if (automatic && radius->count() > 0) {
    std::cerr << "annotate: --radius goes with hand-placed joints, not --auto\n";
    return 2;
  }
  if (automatic) {
    try {
      return run_auto(files[0], files[1], png, against);
    } catch (const std::exception& e) {
      std::cerr << "annotate: " << e.what() << "\n";
      return 1;
    }
  }
  try {
    const smf::Mesh mesh = smf::read_mesh(files[0]);
    const smf::KeypointJoints kj = smf::read_keypoint_joints(files[1], default_radius);
    const Eigen::MatrixXd& joints = kj.positions;
    const smf::KeypointAnnotation a = smf::annotation_from_joints(mesh.V, mesh.F, joints, kj.radii);
    const Eigen::MatrixXd P = smf::keypoint_positions(mesh, a);
    std::cout << std::fixed << std::setprecision(3) << mesh.num_faces() << " faces\n";
    for (int k = 0; k < smf::kNumKeypoints; ++k)
      std::cout << std::setw(16) << smf::keypoint_names()[size_t(k)] << "  faces " << std::setw(3) << a.faces[size_t(k)].size()
                << "  keypoint (" << P(k, 0) << ", " << P(k, 1) << ", " << P(k, 2) << ")  off by "
                << (P.row(k) - joints.row(k)).norm() << "\n";
    smf::write_keypoint_annotation(files[2], a);
    std::cout << "wrote " << files[2] << "\n";
  } catch (const std::exception& e) {
    std::cerr << "annotate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
