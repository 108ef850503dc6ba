#pragma once
// The data layer: readers (NPY, BVH, MD2, rigged assets), keypoints and annotations, 2D keypoints,
// procedural characters and the dataset format.
#include "smf/data/atomic_write.hpp"
#include "smf/data/bvh.hpp"
#include "smf/data/bvh_keypoints.hpp"
#include "smf/data/coco.hpp"
#include "smf/data/keypoint_annotation.hpp"
#include "smf/data/keypoints.hpp"
#include "smf/data/md2.hpp"
#include "smf/data/read_mesh.hpp"
#include "smf/data/npy.hpp"
#include "smf/data/projection.hpp"
#include "smf/data/smoothing.hpp"
#include "smf/data/warning.hpp"
// procedural characters, motions and datasets
#include "smf/data/character.hpp"
#include "smf/data/dataset.hpp"
#include "smf/data/dataset_loader.hpp"
#include "smf/data/decimate.hpp"
#include "smf/data/implicit_surface.hpp"
#include "smf/data/largest_component.hpp"
#include "smf/data/marching_tetrahedra.hpp"
#include "smf/data/motion.hpp"
#include "smf/data/pose.hpp"
#include "smf/data/retarget.hpp"
#include "smf/data/rng.hpp"
#include "smf/data/sequence.hpp"
#include "smf/data/skeleton.hpp"
#include "smf/data/skinning.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/assimp_scene.hpp"
#endif
