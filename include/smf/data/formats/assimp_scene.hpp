#pragma once
// Rigged assets (FBX, glTF, Collada, X, ... — what Mixamo and most tools export) through assimp:
// the rest mesh, and any skeletal animation baked into a mesh sequence by evaluating its linear
// blend skinning per frame. Only with assimp (SMF_HAVE_ASSIMP; smf.hpp includes this header then).
//
// Conventions: all meshes of the scene are joined into one; vertices are welded by position
// (normals, texture coordinates and colours are dropped first, so UV seams do not split the
// surface); the rest mesh is the skinned pose under the nodes' static transforms (the file's
// rest pose), so it lives in the same space as the frames; a posed vertex is sum_b w_b G_b O_b v (G_b the bone node's animated global transform, O_b its
// offset = inverse bind matrix), unskinned meshes follow their node. Axes are the file's (as
// assimp reports them; glTF is Y up); one uniform scale makes the rest mesh `height` metres tall.
#ifndef SMF_HAVE_ASSIMP
#error "smf/data/formats/assimp_scene.hpp needs assimp: install libassimp-dev and reconfigure (SMF_HAVE_ASSIMP)"
#endif

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/formats/collada_counts.hpp"
#include "smf/data/formats/gltf_ranges.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

namespace assimp_detail {

inline Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = m[r][c];
  return e;
}

template <class Key>
size_t key_before(const Key* keys, unsigned n, double t) {  // last key with time <= t (0 if none)
  size_t lo = 0, hi = n;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (keys[mid].mTime <= t ? lo : hi) = mid;
  }
  return lo;
}

template <class Key>
double key_weight(const Key* keys, unsigned n, size_t a, double t) {
  if (a + 1 >= n) return 0.0;
  const double dt = keys[a + 1].mTime - keys[a].mTime;
  return dt > 0 ? std::clamp((t - keys[a].mTime) / dt, 0.0, 1.0) : 0.0;
}

inline Eigen::Vector3d lerp_keys(const aiVectorKey* k, unsigned n, double t, const Eigen::Vector3d& fallback) {
  if (n == 0) return fallback;
  const size_t a = key_before(k, n, t);
  const double w = key_weight(k, n, a, t);
  const size_t b = std::min<size_t>(a + 1, n - 1);
  const Eigen::Vector3d va(k[a].mValue.x, k[a].mValue.y, k[a].mValue.z), vb(k[b].mValue.x, k[b].mValue.y, k[b].mValue.z);
  return (1 - w) * va + w * vb;
}

inline Eigen::Quaterniond slerp_keys(const aiQuatKey* k, unsigned n, double t, const Eigen::Quaterniond& fallback) {
  if (n == 0) return fallback;
  const size_t a = key_before(k, n, t);
  const double w = key_weight(k, n, a, t);
  const size_t b = std::min<size_t>(a + 1, n - 1);
  const Eigen::Quaterniond qa(k[a].mValue.w, k[a].mValue.x, k[a].mValue.y, k[a].mValue.z);
  const Eigen::Quaterniond qb(k[b].mValue.w, k[b].mValue.x, k[b].mValue.y, k[b].mValue.z);
  return qa.normalized().slerp(w, qb.normalized());
}

}  // namespace assimp_detail

class RiggedAsset {
 public:
  // path    any format assimp reads
  // height  the rest mesh is scaled to this Y extent in metres (<= 0 keeps the file's units)
  explicit RiggedAsset(const std::string& path, double height = 1.7) : path_(path), importer_(std::make_shared<Assimp::Importer>()) {
    importer_->SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                              aiComponent_COLORS | aiComponent_TEXCOORDS);
    importer_->SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    check_gltf_ranges(path);     // what Debian's libassimp would read out of bounds
    check_collada_counts(path);  // and the counts it would allocate or loop by
    scene_ = importer_->ReadFile(path, aiProcess_Triangulate | aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices |
                                           aiProcess_SortByPType);
    if (!scene_ || !scene_->mRootNode)
      throw std::runtime_error(path + ": assimp cannot read it: " + std::string(importer_->GetErrorString()));
    if (scene_->mNumMeshes == 0) throw std::runtime_error(path + ": the scene has no triangle mesh");
    collect_nodes(scene_->mRootNode, -1);
    // Faces, and where each mesh's vertices go in the joined mesh.
    int nv = 0, nf = 0;  // joined vertex and triangle counts
    for (unsigned m = 0; m < scene_->mNumMeshes; ++m) {
      const aiMesh* mesh = scene_->mMeshes[m];
      if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      mesh_first_.push_back({m, nv});
      nv += int(mesh->mNumVertices);
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) nf += mesh->mFaces[f].mNumIndices == 3;
    }
    if (nf == 0) throw std::runtime_error(path + ": the scene has no triangles");
    num_vertices_ = nv;
    rest_.F.resize(nf, 3);
    int f_out = 0;
    for (const auto& [m, first] : mesh_first_) {
      const aiMesh* mesh = scene_->mMeshes[m];
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        for (int c = 0; c < 3; ++c) {
          if (face.mIndices[c] >= mesh->mNumVertices)
            throw std::runtime_error(path + ": mesh " + std::to_string(m) + " face " + std::to_string(f) + " has vertex index " +
                                     std::to_string(face.mIndices[c]) + " >= " + std::to_string(mesh->mNumVertices));
          rest_.F(f_out, c) = first + int(face.mIndices[c]);
        }
        ++f_out;
      }
    }
    // Rest: the skinned pose under the nodes' static transforms (the file's rest pose), so that it
    // lives in the same space as the animated frames.
    rest_.V = skin(globals(-1, 0.0));
    if (!rest_.V.allFinite()) throw std::runtime_error(path + ": non-finite vertex coordinates");
    if (height > 0) {
      const double h = mesh_height(rest_.V);
      if (!(h > 0)) throw std::runtime_error(path + ": the rest mesh is flat in Y; cannot scale it to a height");
      scale_ = height / h;
      rest_.V *= scale_;
    }
  }

  const Mesh& rest() const { return rest_; }
  double scale() const { return scale_; }
  int num_animations() const { return int(scene_->mNumAnimations); }
  std::string animation_name(int a) const { return animation(a)->mName.C_Str(); }
  // Duration in seconds.
  double animation_duration(int a) const { return animation(a)->mDuration / ticks_per_second(a); }

  // #V by 3 vertex positions of animation `a` at `seconds` (clamped to the animation's keys).
  Eigen::MatrixXd pose(int a, double seconds) const { return skin(globals(a, seconds * ticks_per_second(a))) * scale_; }

  // Where node `name` (a bone's joint) lies in the rest pose: the rest mesh's space and scale.
  Eigen::Vector3d rest_node_position(const std::string& name) const {
    const auto it = node_index_.find(name);
    if (it == node_index_.end()) throw std::invalid_argument(path_ + ": no node '" + name + "'");
    return globals(-1, 0.0)[size_t(it->second)].block<3, 1>(0, 3) * scale_;
  }

  // Animation `a` sampled at `fps` from 0 to its duration: [frame] #V by 3.
  std::vector<Eigen::MatrixXd> bake(int a, double fps) const {
    if (!(fps > 0)) throw std::invalid_argument("RiggedAsset::bake: fps must be > 0");
    const double d = animation_duration(a);
    const long n = long(std::floor(d * fps + 1e-6)) + 1;
    if (n > 1000000) throw std::invalid_argument(path_ + ": animation " + std::to_string(a) + " would bake to over 1e6 frames");
    std::vector<Eigen::MatrixXd> frames;
    for (long i = 0; i < n; ++i) frames.push_back(pose(a, double(i) / fps));
    return frames;
  }

 private:
  // Linear blend skinning of every mesh under node transforms G (file units).
  Eigen::MatrixXd skin(const std::vector<Eigen::Matrix4d>& G) const {
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(num_vertices_, 3);
    for (const auto& [m, first] : mesh_first_) {
      const aiMesh* mesh = scene_->mMeshes[m];
      if (mesh->mNumBones == 0) {
        const Eigen::Matrix4d& M = G[size_t(mesh_node(m))];
        for (unsigned v = 0; v < mesh->mNumVertices; ++v)
          V.row(first + int(v)) = (M * point(mesh->mVertices[v])).head<3>().transpose();
        continue;
      }
      std::vector<double> weight_sum(mesh->mNumVertices, 0.0);
      for (unsigned b = 0; b < mesh->mNumBones; ++b) {
        const aiBone* bone = mesh->mBones[b];
        const auto it = node_index_.find(bone->mName.C_Str());
        if (it == node_index_.end())
          throw std::runtime_error(path_ + ": bone '" + std::string(bone->mName.C_Str()) + "' has no node in the hierarchy");
        const Eigen::Matrix4d M = G[size_t(it->second)] * assimp_detail::to_eigen(bone->mOffsetMatrix);
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
          const aiVertexWeight& vw = bone->mWeights[w];
          if (vw.mVertexId >= mesh->mNumVertices) continue;
          V.row(first + int(vw.mVertexId)) += vw.mWeight * (M * point(mesh->mVertices[vw.mVertexId])).head<3>().transpose();
          weight_sum[vw.mVertexId] += vw.mWeight;
        }
      }
      // Normalize the weights (exporters round them); a vertex no bone holds follows the mesh's node.
      const Eigen::Matrix4d& M = G[size_t(mesh_node(m))];
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        if (weight_sum[v] > 1e-8) V.row(first + int(v)) /= weight_sum[v];
        else V.row(first + int(v)) = (M * point(mesh->mVertices[v])).head<3>().transpose();
      }
    }
    return V;
  }

  static Eigen::Vector4d point(const aiVector3D& v) { return Eigen::Vector4d(v.x, v.y, v.z, 1.0); }

  const aiAnimation* animation(int a) const {
    if (a < 0 || a >= num_animations())
      throw std::invalid_argument(path_ + ": animation " + std::to_string(a) + " out of range [0, " +
                                  std::to_string(num_animations()) + ")");
    return scene_->mAnimations[a];
  }
  double ticks_per_second(int a) const {
    const double t = animation(a)->mTicksPerSecond;
    return t > 0 ? t : 25.0;  // assimp's documented default when the file gives none
  }

  void collect_nodes(const aiNode* n, int parent) {
    const int self = int(nodes_.size());
    nodes_.push_back(n);
    parent_.push_back(parent);
    node_index_.emplace(n->mName.C_Str(), self);
    for (unsigned m = 0; m < n->mNumMeshes; ++m) mesh_owner_.emplace(n->mMeshes[m], self);
    for (unsigned c = 0; c < n->mNumChildren; ++c) collect_nodes(n->mChildren[c], self);
  }
  int mesh_node(unsigned m) const {
    const auto it = mesh_owner_.find(m);
    return it == mesh_owner_.end() ? 0 : it->second;
  }

  // Global transform of every node; a < 0: the static (bind) hierarchy.
  std::vector<Eigen::Matrix4d> globals(int a, double ticks) const {
    std::map<std::string, const aiNodeAnim*> channel;
    if (a >= 0)
      for (unsigned c = 0; c < animation(a)->mNumChannels; ++c)
        channel[animation(a)->mChannels[c]->mNodeName.C_Str()] = animation(a)->mChannels[c];
    std::vector<Eigen::Matrix4d> G(nodes_.size());
    for (size_t i = 0; i < nodes_.size(); ++i) {
      Eigen::Matrix4d L = assimp_detail::to_eigen(nodes_[i]->mTransformation);
      const auto it = channel.find(nodes_[i]->mName.C_Str());
      if (it != channel.end()) {
        const aiNodeAnim* ch = it->second;
        // Missing key tracks keep the node's own component.
        const Eigen::Vector3d t0 = L.block<3, 1>(0, 3);
        Eigen::Matrix3d Rm, Sm;
        Eigen::Affine3d(L).computeRotationScaling(&Rm, &Sm);
        const Eigen::Vector3d t = assimp_detail::lerp_keys(ch->mPositionKeys, ch->mNumPositionKeys, ticks, t0);
        const Eigen::Quaterniond q = assimp_detail::slerp_keys(ch->mRotationKeys, ch->mNumRotationKeys, ticks, Eigen::Quaterniond(Rm));
        const Eigen::Vector3d s = assimp_detail::lerp_keys(ch->mScalingKeys, ch->mNumScalingKeys, ticks, Sm.diagonal());
        L.setIdentity();
        L.block<3, 3>(0, 0) = q.toRotationMatrix() * s.asDiagonal();
        L.block<3, 1>(0, 3) = t;
      }
      G[i] = parent_[i] < 0 ? L : Eigen::Matrix4d(G[size_t(parent_[i])] * L);
    }
    return G;
  }

  std::string path_;
  std::shared_ptr<Assimp::Importer> importer_;  // owns scene_
  const aiScene* scene_ = nullptr;
  std::vector<const aiNode*> nodes_;  // pre-order: parents first
  std::vector<int> parent_;
  std::map<std::string, int> node_index_;
  std::map<unsigned, int> mesh_owner_;
  std::vector<std::pair<unsigned, int>> mesh_first_;  // (mesh, first joined vertex)
  int num_vertices_ = 0;
  Mesh rest_;
  double scale_ = 1.0;
};

}  // namespace smf
