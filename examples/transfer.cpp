// transfer: animate a target mesh with a keypoint motion through a trained SMF checkpoint.
//   transfer --checkpoint model.smf --mesh target.obj|.md2 --annotation keypoints.json
//            --motion motion.bvh|keypoints.npy|coco.json [--joint-map map.json] [--fps F]
//            [--frames N] [--wks-cache DIR] [--face-chunk N] [--placement absolute|relative] [--no-fit | --fit-relative FRAME] [--joints]
//            [--no-obj] [--preview PNG] --out DIR
// --preview writes a contact sheet of 8 evenly spaced frames (front and side views, data/formats/preview.hpp).
// A 3D motion is first fitted to the target (data/keypoints/fit_motion.hpp: the target's bone lengths, the
// motion's heading turned to the target's facing; a BVH's joints onto the target's joints read back from
// its annotation, each keypoint's offset from its joint turned with the bone leaving the joint; --joints says a
// .npy motion holds joints too); --no-fit plays its keypoints as they are;
// --fit-relative FRAME turns the target's rest bones as the motion turns its bones away from its
// frame FRAME, one that stands as the target's rest pose does (CMU clips open with a T-pose:
// frame 0 for a T-pose character; fit_keypoints_relative): the annotation then need not agree with
// the mocap skeleton's joints, but a pose of its own in that frame is carried into every frame. A BVH's
// joints drive the target's joints, read back from its annotation, each keypoint turned with the bone
// leaving its joint (fit_keypoints_by_joints): bones pivot where the body's do.
// writes DIR/frame_0000.obj ... (one per frame, the target's units), DIR/frames.npy
// (T x V x 3 float32), and DIR/motion.pc2 with DIR/rest.obj: a point cache in the rest OBJ's
// vertex order (Blender: import rest.obj, add a Mesh Cache modifier on motion.pc2), and
// DIR/motion.glb: the animation as glTF 2.0 binary (model/glb_frame_sink.hpp; Blender's File >
// Import > glTF, three.js, any glTF viewer; a 3D motion's keypoints in its extras for viewer/index.html),
// at the motion's fps (30 when it does not say). Every input
// is checked (checkpoint config, motion's keypoint count and dimension against the model's, mesh,
// annotation) before any network work.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

#include "command_line.hpp"

#include "smf/data/keypoints/fit_motion.hpp"
#include "smf/data/keypoints/joints_from_annotation.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/formats/preview.hpp"
#include "smf/model/glb_frame_sink.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/motion_input.hpp"
#include "smf/data/formats/read_mesh.hpp"
#include "smf/model/streaming_inference.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Animates a target mesh with a keypoint motion through a trained SMF checkpoint: DIR/frame_*.obj, frames.npy, "
               "motion.pc2 with rest.obj, motion.glb.", "transfer"};
  smf_examples::TextOptions text;
  text.add(app, "checkpoint", "trained model (.smfc)")->required();
  text.add(app, "mesh", "target mesh: .obj, .md2, or any format assimp reads (.fbx, .gltf, .glb, .dae, .x, ...; its rest pose)")->required();
  text.add(app, "annotation", "the target's keypoint annotation (.json)")->required();
  text.add(app, "motion", "motion: .bvh, keypoints.npy or COCO/OpenPose .json")->required();
  text.add(app, "out", "output folder")->required();
  text.add(app, "joint-map", "BVH joint names to keypoints (.json)");
  text.add(app, "wks-cache", "folder of cached WKS descriptors");
  text.add(app, "placement", "absolute or relative");
  text.add(app, "preview", "a contact sheet of 8 frames (.png)");
  double fps = 0;
  int64_t frames = 0, face_chunk = 0;
  bool no_obj = false, no_fit = false, joints = false;
  int64_t rest_frame = -1;
  app.add_option("--fps", fps, "resample a BVH motion to this rate")->check(smf_examples::positive());
  app.add_option("--frames", frames, "at most this many frames")->check(smf_examples::positive());
  app.add_option("--face-chunk", face_chunk, "faces per chunk of inference")->check(smf_examples::positive());
  app.add_flag("--no-obj", no_obj, "no OBJ per frame");
  app.add_flag("--no-fit", no_fit, "play a 3D motion's keypoints as they are (not fitted to the target's bones and facing)");
  app.add_flag("--joints", joints,
               "a .npy motion holds a skeleton's joint centres (mocap), not keypoints on a surface: fitted through the target's joints, as a BVH is");
  app.add_option("--fit-relative", rest_frame,
                 "FRAME: turn the target's rest bones as the motion turns its own away from its frame FRAME, one that stands as the target does")
      ->check(smf_examples::non_negative())
      ->excludes("--no-fit");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  std::map<std::string, std::string> a = text.given(app);
  const bool write_objs = !no_obj, fit = !no_fit;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    // 1. The model (its file read once), the motion against it, the mesh and its annotation.
    auto model = smf::load_model_checkpoint(a["checkpoint"]);
    const smf::SmfConfig& config = model->config;
    smf::MotionOptions mo;
    mo.joint_map = a.count("joint-map") ? a["joint-map"] : "";
    mo.fps = fps;
    const smf::Placement placement = smf::parse_placement(a.count("placement") ? a["placement"] : "absolute");
    mo.frames = frames;
    mo.height = config.character_height;
    smf::KeypointMotion motion = smf::read_keypoint_motion(a["motion"], mo);
    if (motion.dim != config.keypoint_dim)
      throw std::invalid_argument(a["motion"] + ": a " + std::to_string(motion.dim) + "D motion, but " + a["checkpoint"] +
                                  " was trained on " + std::to_string(config.keypoint_dim) + "D keypoints");
    if (joints && motion.dim != 3) throw std::invalid_argument(a["motion"] + ": --joints needs a 3D motion (it has " + std::to_string(motion.dim) + "D keypoints)");
    motion.joints = motion.joints || joints;
    if (rest_frame >= 0 && (motion.dim != 3 || rest_frame >= motion.num_frames()))
      throw std::invalid_argument(a["motion"] + ": --fit-relative " + std::to_string(rest_frame) + " needs a 3D motion with that frame (it has " +
                                  std::to_string(motion.num_frames()) + " frames of " + std::to_string(motion.dim) + "D keypoints)");
    if (motion.keypoints.cols() / motion.dim != config.num_keypoints)
      throw std::invalid_argument(a["motion"] + ": " + std::to_string(motion.keypoints.cols() / motion.dim) + " keypoints, the model takes " +
                                  std::to_string(config.num_keypoints));
    const smf::Mesh mesh = smf::read_mesh(a["mesh"]);
    const smf::KeypointAnnotation annotation = smf::read_keypoint_annotation(a["annotation"], int(mesh.F.rows()));
    // 2. The one-time preprocessing of the target (the mesh validated there, once).
    smf::InferenceOptions io;
    io.source = a["mesh"];
    io.placement = placement;
    io.wks_cache_dir = a.count("wks-cache") ? a["wks-cache"] : "";
    if (face_chunk > 0) io.face_chunk = face_chunk;
    smf::StreamingInference<float> inference(*model, smf::prepare_inference_target(*model, mesh, annotation, io));
    const double t_prep = seconds_since(t0);
    std::cerr << "transfer: " << mesh.F.rows() << " faces, " << motion.num_frames() << " frames of " << motion.dim
              << "D keypoints; preprocessing " << t_prep << " s\n";
    // 3. Stream the frames.
    const std::string out = a["out"];
    std::filesystem::create_directories(out);
    const auto& target = inference.target();
    // a BVH's joints drive the target's joints, read back from its annotation (network units)
    auto target_joints = [&] { return smf::joints_from_annotation(mesh.V * target.scale, mesh.F, annotation).joints; };
    if (rest_frame >= 0) {
      const smf::KeypointMatrix rest = smf::keypoint_frame(motion.keypoints, rest_frame);
      if (motion.joints) {
        motion.keypoints = smf::fit_keypoints_by_joints(motion.keypoints, rest, target_joints(), target.rest_keypoints, true);
      } else {
        motion.keypoints = smf::fit_keypoints_relative(motion.keypoints, rest, target.rest_keypoints, true);
      }
    } else if (fit && motion.dim == 3) {
      motion.keypoints = motion.joints ? smf::fit_keypoints_to_target_by_joints(motion.keypoints, target_joints(), target.rest_keypoints)
                                       : smf::fit_keypoints_to_target(motion.keypoints, target.rest_keypoints);
    }
    smf::NpyFrameSink npy((std::filesystem::path(out) / "frames.npy").string(), motion.num_frames(), target.num_vertices());
    smf::Pc2FrameSink pc2((std::filesystem::path(out) / "motion.pc2").string(), motion.num_frames(), target.num_vertices());
    smf::GlbFrameSink glb((std::filesystem::path(out) / "motion.glb").string(), target.rest.F, motion.num_frames(), target.num_vertices(),
                          motion.fps > 0 ? motion.fps : 30.0);
    const auto& parents = smf::keypoint_parents();  // the keypoints ride along for viewer/index.html (3D only)
    if (motion.dim == 3) glb.keypoints(motion.keypoints / target.scale, std::vector<int>(parents.begin(), parents.end()));
    smf::write_obj((std::filesystem::path(out) / "rest.obj").string(), target.rest);  // the point cache's vertex order
    smf::ObjFrameSink obj(out, target.rest.F);
    const int64_t n = motion.num_frames();
    std::vector<int64_t> shown;  // the preview's frames, evenly spaced
    std::vector<Eigen::MatrixXd> shown_frames, shown_keypoints;
    const int columns = int(std::min<int64_t>(8, n));
    for (int i = 0; i < columns && a.count("preview"); ++i) shown.push_back(columns == 1 ? 0 : int64_t(i) * (n - 1) / (columns - 1));
    inference.run(smf::motion_tensor<float>(motion), [&](int64_t t, const Eigen::MatrixXd& V) {
      npy(t, V);
      pc2(t, V);
      glb(t, V);
      if (write_objs) obj(t, V);
      if (std::find(shown.begin(), shown.end(), t) != shown.end()) {
        shown_frames.push_back(V);
        if (motion.dim == 3) shown_keypoints.push_back(smf::keypoint_frame(motion.keypoints, t) / target.scale);
      }
      if ((t + 1) % 32 == 0 || t + 1 == n) std::cerr << "\rtransfer: frame " << t + 1 << " / " << n << std::flush;
    });
    npy.finish();
    pc2.finish();
    glb.finish();
    if (a.count("preview")) {
      smf::PreviewOptions po;
      po.title = std::filesystem::path(a["mesh"]).filename().string() + " <- " + std::filesystem::path(a["motion"]).filename().string();
      smf::write_preview_png(a["preview"], target.rest.F, shown_frames, shown, shown_keypoints, po);
      std::cerr << "\ntransfer: preview " << a["preview"];
    }
    const double t_run = seconds_since(t0) - t_prep;
    std::cerr << "\ntransfer: wrote " << n << " frames to " << out << " in " << t_run << " s (" << double(n) / t_run
              << " frames/s, writing included)\n";
  } catch (const std::exception& e) {
    smf_examples::print_error("transfer", e);
    return 1;
  }
  return 0;
}
