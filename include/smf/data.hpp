#pragma once
// The data layer, by concern:
//   formats/    files in and out: BVH, MD2, rigged assets (assimp), meshes, PNG plots and previews
//   keypoints/  the 22 keypoints: annotations (by hand, automatic, propagated), BVH and COCO/OpenPose
//               keypoints, projection and smoothing, motion fitted and retargeted to a target, and
//               the keypoint skinning every model is compared with
//   synth/      procedural characters, skeletons, poses, motions, skinning and secondary motion
//   dataset/    the dataset format: generation, sequences and the windowed loader
#include "smf/data/formats/bvh.hpp"
#include "smf/data/formats/gltf_ranges.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/data/formats/png_plot.hpp"
#include "smf/data/formats/preview.hpp"
#include "smf/data/formats/read_mesh.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/formats/assimp_scene.hpp"
#endif
#include "smf/data/keypoints/annotation_jitter.hpp"
#include "smf/data/keypoints/annotation_transfer.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/body_faces.hpp"
#include "smf/data/keypoints/bvh_keypoints.hpp"
#include "smf/data/keypoints/coco.hpp"
#include "smf/data/keypoints/contour_centroid.hpp"
#include "smf/data/keypoints/fit_motion.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoint_skinning.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/data/keypoints/projection.hpp"
#include "smf/data/keypoints/retarget.hpp"
#include "smf/data/keypoints/smoothing.hpp"
#include "smf/data/keypoints/vertex_graph.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/implicit_surface.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/data/synth/pose.hpp"
#include "smf/data/synth/secondary_motion.hpp"
#include "smf/data/synth/skeleton.hpp"
#include "smf/data/synth/skinning.hpp"
#include "smf/data/dataset/dataset.hpp"
#include "smf/data/dataset/dataset_loader.hpp"
#include "smf/data/dataset/sequence.hpp"
