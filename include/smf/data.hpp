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
#include "smf/data/npy.hpp"
#include "smf/data/projection.hpp"
#include "smf/data/smoothing.hpp"
#include "smf/data/warning.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/assimp_scene.hpp"
#endif
