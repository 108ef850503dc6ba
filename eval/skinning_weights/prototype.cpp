// Build and run (from the repository root, Debian's tinyobjloader):
//   g++ -O2 -fopenmp -std=c++17 -Iinclude -I/usr/include/eigen3 eval/skinning_weights/prototype.cpp -o /tmp/prototype -ltinyobjloader
//   /tmp/prototype /work/data/smf_v2 1000 1e-3 128   # steps lr hidden
// Prototype: learned per-vertex skinning weights from bone-relative geometry, trained across
// characters by the exact normal-equation loss over all their training frames.
#include <smf/data/dataset/sequence.hpp>
#include <smf/data/keypoints/keypoint_skinning.hpp>
#include <smf/geom/face_normals.hpp>
#include <smf/geom/face_areas.hpp>
#include <smf/nn.hpp>
#include <smf/nn/adam.hpp>
#include <smf/tensor.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <smf/model/mesh_inputs.hpp>
using namespace smf;
using T = double;
static const int B = 22, NF = 4;

struct Char {
  std::string name; Mesh rest; KeypointAnnotation ann; std::shared_ptr<KeypointSkinning> ks;
  double cm; Eigen::MatrixXd feat; // V by B*NF
  Tensor<T> Q, b; double c = 0; long frames = 0; // [V,B,B], [V,1,B]
};

Eigen::MatrixXd vertex_features(const Mesh& m, const KeypointSkinning& ks) {
  const int V = m.num_vertices();
  Skeleton sk; sk.joints = ks.rest_keypoints();
  std::array<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>, B> bones;
  for (int j = 0; j < B; ++j) bones[j] = joint_bones(sk, j);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V, 3);
  Eigen::MatrixXd FN = face_normals(m.V, m.F); Eigen::VectorXd A = face_areas(m.V, m.F);
  for (int f = 0; f < m.num_faces(); ++f) for (int c = 0; c < 3; ++c) N.row(m.F(f, c)) += A(f) * FN.row(f);
  N.rowwise().normalize();
  const double H = m.V.col(1).maxCoeff() - m.V.col(1).minCoeff();
  Eigen::MatrixXd out(V, B * NF);
  for (int v = 0; v < V; ++v) {
    Eigen::Vector3d x = m.V.row(v).transpose();
    std::array<double, B> d; std::array<Eigen::Vector3d, B> q; double dmin = 1e30;
    for (int j = 0; j < B; ++j) {
      d[j] = 1e30;
      for (auto& s : bones[j]) {
        Eigen::Vector3d ab = s.second - s.first;
        double t = std::clamp((x - s.first).dot(ab) / std::max(ab.squaredNorm(), 1e-20), 0.0, 1.0);
        Eigen::Vector3d p = s.first + t * ab; double dd = (x - p).norm();
        if (dd < d[j]) d[j] = dd, q[j] = p;
      }
      dmin = std::min(dmin, d[j]);
    }
    for (int j = 0; j < B; ++j) {
      Eigen::Vector3d u = (q[j] - x).normalized();
      out(v, NF * j + 0) = d[j] / H * 5;
      out(v, NF * j + 1) = std::log(std::max(d[j], 1e-9) / std::max(dmin, 1e-9));
      out(v, NF * j + 2) = ks.weights()(v, j);
      out(v, NF * j + 3) = N.row(v).dot(u);
    }
  }
  return out;
}

std::array<Eigen::Matrix3d, B> rot(const KeypointMatrix& r, const Eigen::MatrixXd& kp, int t, KeypointMatrix& g) {
  for (int k = 0; k < B; ++k) for (int c = 0; c < 3; ++c) g(k, c) = kp(t, 3 * k + c);
  return keypoint_rotations(r, g);
}

int main(int argc, char** argv) {
  std::string root = argv[1];
  int steps = argc > 2 ? atoi(argv[2]) : 2000; double lr = argc > 3 ? atof(argv[3]) : 1e-3; int hidden = argc > 4 ? atoi(argv[4]) : 128;
  double wd = argc > 5 ? atof(argv[5]) : 0;
  std::set<std::string> test_chars = {"c04_human", "c05_human", "c08_human", "c10_human"}, test_motions = {"arm_raises", "jump", "punches"};
  std::map<std::string, Char> chars; std::map<std::string, std::vector<std::string>> seqs;
  for (auto& e : std::filesystem::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    std::string n = e.path().filename(); auto p = n.find('-');
    seqs[n.substr(0, p)].push_back(n);
  }
  for (auto& [cn, list] : seqs) {
    std::sort(list.begin(), list.end());
    Char& ch = chars[cn]; ch.name = cn;
    Sequence s0 = read_sequence(root + "/" + list[0]);
    ch.rest = s0.rest; ch.ann = s0.annotation; ch.ks = std::make_shared<KeypointSkinning>(ch.rest, ch.ann);
    ch.cm = 170.0 / (ch.rest.V.col(1).maxCoeff() - ch.rest.V.col(1).minCoeff());
    ch.feat = vertex_features(ch.rest, *ch.ks);
    if (test_chars.count(cn)) continue;
    const int V = ch.rest.num_vertices();
    std::vector<Eigen::Matrix<double, B, B>> AtA(V, Eigen::Matrix<double, B, B>::Zero());
    std::vector<Eigen::Matrix<double, B, 1>> Aty(V, Eigen::Matrix<double, B, 1>::Zero());
    const KeypointMatrix r = ch.ks->rest_keypoints();
    for (auto& sn : list) {
      if (test_motions.count(sn.substr(sn.find('-') + 1))) continue;
      Sequence s = read_sequence(root + "/" + sn);
      for (int t = 0; t < s.num_frames(); t += 2) {
        KeypointMatrix g; auto R = rot(r, s.keypoints, t, g);
#pragma omp parallel for
        for (int v = 0; v < V; ++v) {
          Eigen::Matrix<double, 3, B> Am;
          for (int j = 0; j < B; ++j) Am.col(j) = R[j] * (ch.rest.V.row(v) - r.row(j)).transpose() + g.row(j).transpose();
          Eigen::Vector3d y = s.frames[t].row(v).transpose();
          AtA[v] += Am.transpose() * Am; Aty[v] += Am.transpose() * y;
        }
        for (int v = 0; v < V; ++v) ch.c += s.frames[t].row(v).squaredNorm();
        ++ch.frames;
      }
    }
    ch.Q = Tensor<T>::empty({V, B, B}); ch.b = Tensor<T>::empty({V, 1, B});
    for (int v = 0; v < V; ++v) for (int i = 0; i < B; ++i) { ch.b[v * B + i] = Aty[v](i); for (int k = 0; k < B; ++k) ch.Q[(v * B + i) * B + k] = AtA[v](i, k); }
    std::cerr << cn << " V " << V << " frames " << ch.frames << "\n";
  }
  nn::Rng rng(1);
  nn::MLP<T> net(nn::MLPOptions({B * NF, hidden, hidden, B}).with_zero_last(), rng);
  auto weights = [&](const Char& ch) {
    const int V = ch.rest.num_vertices();
    Tensor<T> base = Tensor<T>::empty({V, B});
    for (int v = 0; v < V; ++v) for (int j = 0; j < B; ++j) base[v * B + j] = std::log(std::max(ch.ks->weights()(v, j), 1e-6));
    auto x = Var<T>::constant(to_tensor<T>(ch.feat, {V, B * NF}));
    return softmax(add(Var<T>::constant(base), net(x)), -1);  // [V, B]
  };
  nn::Adam<T> opt(net, nn::AdamOptions().with_lr(lr).with_weight_decay(wd));
  for (int step = 0; step <= steps; ++step) {
    net.zero_grad();
    Var<T> total; int n = 0;
    for (auto& [cn, ch] : chars) {
      if (!ch.frames) continue;
      const int V = ch.rest.num_vertices();
      Var<T> w = reshape(weights(ch), {V, 1, B});
      Var<T> quad = sum(mul(matmul(w, Var<T>::constant(ch.Q)), w)) - T(2) * sum(mul(w, Var<T>::constant(ch.b)));
      Var<T> l = (quad + T(ch.c)) * T(ch.cm * ch.cm / (double(V) * ch.frames));
      total = n++ ? add(total, l) : l;
    }
    total = total * T(1.0 / n);
    if (step % 200 == 0) std::cerr << "step " << step << " train rms " << std::sqrt(total.item()) << " cm\n";
    if (step == steps) break;
    backward(total); opt.step();
  }
  // evaluate: every character on test motions; test characters on all motions
  NoGradGuard ng;
  std::map<std::string, std::array<double, 6>> agg;  // set -> ks sum, learned sum, count
  for (auto& [cn, list] : seqs) {
    Char& ch = chars[cn];
    const int V = ch.rest.num_vertices();
    Tensor<T> wt = weights(ch).value();
    Eigen::MatrixXd W(V, B); for (int v = 0; v < V; ++v) for (int j = 0; j < B; ++j) W(v, j) = wt[v * B + j];
    const KeypointMatrix r = ch.ks->rest_keypoints();
    for (auto& sn : list) {
      std::string m = sn.substr(sn.find('-') + 1);
      bool tc = test_chars.count(cn), tm = test_motions.count(m);
      std::string set = tc && tm ? std::string("S3") : tc ? std::string("S2") : tm ? std::string(cn.find("quad") != std::string::npos ? "S5" : "S1") : std::string();
      if (set.empty()) continue;
      Sequence s = read_sequence(root + "/" + sn);
      double eks = 0, el = 0, sks = 0, sl = 0;
      for (int t = 0; t < s.num_frames(); ++t) {
        KeypointMatrix g; auto R = rot(r, s.keypoints, t, g);
        Eigen::MatrixXd X = ch.ks->deform(g);
        for (int v = 0; v < V; ++v) {
          Eigen::Vector3d p = Eigen::Vector3d::Zero();
          for (int j = 0; j < B; ++j) p += W(v, j) * (R[j] * (ch.rest.V.row(v) - r.row(j)).transpose() + g.row(j).transpose());
          Eigen::Vector3d y = s.frames[t].row(v).transpose();
          el += (p - y).norm() * ch.cm; eks += (X.row(v).transpose() - y).norm() * ch.cm; sl += (p-y).squaredNorm()*ch.cm*ch.cm; sks += (X.row(v).transpose() - y).squaredNorm()*ch.cm*ch.cm;
        }
      }
      auto& a = agg[set]; a[0] += eks; a[1] += el; a[3] += sks; a[4] += sl; a[2] += double(V) * s.num_frames();
    }
  }
  for (auto& [set, a] : agg) std::printf("%s  KS %.4f  learned %.4f cm  (%.1f%%)  rms KS %.4f learned %.4f\n", set.c_str(), a[0] / a[2], a[1] / a[2], 100 * (a[1] / a[0] - 1), std::sqrt(a[3]/a[2]), std::sqrt(a[4]/a[2]));
}
