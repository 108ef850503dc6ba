#!/usr/bin/python3
"""The SMF model of include/smf/model/ in eager PyTorch: the peer of the C++ benchmarks.

Run with Debian's python3 (python3-torch, python3-scipy, libopenblas0-openmp); never part of the tests.

  smf_torch.py check DIR            compare with what `peer_smf export --outputs 1 [--train 1]` wrote
  smf_torch.py infer DIR [--reps 3] streaming inference of DIR's motion (frames/s, peak memory)
  smf_torch.py train DIR [--reps 5] one training step on DIR's mesh (ms, peak memory)

DIR is written by peer_smf (peer_smf.cpp): the C++ model's parameters by name, the target's network
inputs (scaled rest mesh, per-face inputs with their WKS, J0, bases, keypoint annotation) and a
walking motion, so both sides run the same weights on the same inputs. Preprocessing (the Poisson
factorization, PointNet, f_D's per-face part) is not timed, as in bench_inference.

What it does, stage by stage, as the C++ side (streaming_inference.hpp, smf_model.hpp):
  Kinetic Codes   nn.TransformerEncoder (pre-norm layers, final LayerNorm) over the motion
  f_D             the split first layer: [J0, C] part once per mesh, the code part once per frame,
                  one broadcast add to [W, chunk, h0]; then the MLP per face (chunks of 1024 faces)
  temporal        E_P, E_C (1-layer nn.TransformerEncoder over each face's W tokens), f_C's first
                  layer split the same way (window part once per window, PE(t) part once per step),
                  Euler steps, W_p; two chains of windows cross-faded (the default) or one
  Poisson         scipy's SuperLU (splu, symmetric mode, MMD ordering on A^T + A: Debian has no
                  CHOLMOD binding for Python), factorized once per mesh, inside a torch.autograd.Function
                  whose forward and backward are solves with the same factor, the right-hand sides
                  of all frames as one block, float64 as in C++
  placement       the keypoint faces' mean on the keypoints' mean (absolute), in the target's units
Not covered: the local corrective frame, 2D keypoints with displacements from the rest pose,
several connected components (the C++ joins them): the peer checks and refuses.
"""
import argparse
import json
import math
import os
import resource
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import torch
import torch.nn as nn
import torch.nn.functional as Fn


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def sinusoidal(positions, dim, max_period):
    """nn/positional_encoding.hpp: pe[t, 2i] = sin(t w_i), pe[t, 2i+1] = cos(t w_i), w_i = P^(-2i/dim)."""
    pos = np.asarray(positions, dtype=np.float64)[:, None]
    c = np.arange(dim)
    ang = pos * np.power(max_period, -(c - c % 2) / dim)
    return torch.from_numpy(np.where(c % 2 == 1, np.cos(ang), np.sin(ang)).astype(np.float32))


class MLP(nn.Module):
    """nn/mlp.hpp: Linear layers with ReLU between them (and after the last with activate_last)."""

    def __init__(self, widths, activate_last=False):
        super().__init__()
        self.layers = nn.ModuleList(nn.Linear(a, b) for a, b in zip(widths[:-1], widths[1:]))
        self.activate_last = activate_last

    def forward_from(self, first, h):
        if first > 0:
            h = Fn.relu(h)
        n = len(self.layers)
        for i in range(first, n):
            h = self.layers[i](h)
            if i + 1 < n or self.activate_last:
                h = Fn.relu(h)
        return h

    def forward(self, x):
        return self.forward_from(0, x)


def transformer(dim, heads, ff, layers):
    """nn/transformer_encoder.hpp: pre-norm layers (ReLU feed-forward) and a final LayerNorm."""
    layer = nn.TransformerEncoderLayer(dim, heads, ff, dropout=0.0, activation="relu", layer_norm_eps=1e-5,
                                       batch_first=True, norm_first=True)
    kw = {"enable_nested_tensor": False} if "enable_nested_tensor" in nn.TransformerEncoder.__init__.__code__.co_varnames else {}
    return nn.TransformerEncoder(layer, layers, norm=nn.LayerNorm(dim, eps=1e-5), **kw)


def split_linear(layer, x, col0, col1, bias=False):
    """split_linear.hpp: the columns [col0, col1) of a layer's weight applied to their part of the input."""
    return Fn.linear(x, layer.weight[:, col0:col1], layer.bias if bias else None)


class SequenceCoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        md = c["num_keypoints"] * c["keypoint_dim"]
        self.in_proj = nn.Linear(md, c["kc_dim"])
        self.encoder = transformer(c["kc_dim"], c["kc_heads"], c["kc_ff"], c["kc_layers"])
        self.out_proj = nn.Linear(c["kc_dim"], md)
        self.dim = c["kc_dim"]

    def forward(self, x):  # [B, T, K*D]
        h = self.in_proj(x) + sinusoidal(range(x.shape[1]), self.dim, 10000.0)
        return self.out_proj(self.encoder(h))


class KineticCodes(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.encoder, self.decoder = SequenceCoder(c), SequenceCoder(c)
        self.chunk, self.overlap = c["kc_chunk"], c["kc_overlap"]

    def encode_sequence(self, x):  # [T, K*D], chunks cross-faded as kinetic_codes.hpp
        n = x.shape[0]
        if n <= self.chunk:
            return self.encoder(x[None])[0]
        out, weight, start = torch.zeros_like(x), torch.zeros(n, 1), 0
        while True:
            ln = min(self.chunk, n - start)
            y = self.encoder(x[None, start:start + ln])[0]
            t = torch.arange(ln, dtype=torch.float32)
            w = torch.ones(ln)
            if start > 0:
                w = torch.where(t < self.overlap, (t + 1) / (self.overlap + 1), w)
            if start + ln < n:
                w = torch.where(t >= ln - self.overlap, torch.minimum(w, (ln - t) / (self.overlap + 1)), w)
            out[start:start + ln] += w[:, None] * y
            weight[start:start + ln] += w[:, None]
            if start + ln >= n:
                break
            start += self.chunk - self.overlap
        return out / weight


class PointNet(nn.Module):
    """nn/pointnet.hpp: local MLP, max-pooled global MLP, head on [local, global] (first layer split)."""

    def __init__(self, c):
        super().__init__()
        fin = 6 + c["wks_energies"] + (22 if c["deformation_prior"] == "skinning" else 0)
        self.local = MLP([fin, c["pn_local"]], activate_last=True)
        self.global_ = MLP([c["pn_local"], c["pn_global"]], activate_last=True)
        self.head = MLP([c["pn_local"] + c["pn_global"], c["pn_hidden"], c["face_feature_dim"]])
        self.nl = c["pn_local"]

    def forward(self, x):  # [F, in]
        loc = self.local(x)
        glob = self.global_(loc).max(dim=-2, keepdim=True).values
        first = self.head.layers[0]
        h = split_linear(first, loc, 0, self.nl, bias=True) + split_linear(first, glob, self.nl, first.in_features)
        return self.head.forward_from(1, h)


class Deformation(nn.Module):
    """deformation_module.hpp: f_D with its first layer split over [J 9, z K*D, C c]."""

    def __init__(self, c):
        super().__init__()
        self.md, self.skinning = c["num_keypoints"] * c["keypoint_dim"], c["deformation_prior"] == "skinning"
        self.mlp = MLP([9 + self.md + c["face_feature_dim"]] + c["fd_hidden"] + [9])

    def mesh_part(self, J0, C):  # [F, h0], bias included
        l0, c0 = self.mlp.layers[0], 9 + self.md
        part = split_linear(l0, C, c0, l0.in_features, bias=True)
        return part if self.skinning else part + split_linear(l0, J0, 0, 9)

    def forward(self, mesh_part, J0, z, prior=None):  # z [T, K*D] -> J [T, F, 9]
        l0 = self.mlp.layers[0]
        pre = mesh_part[None] + split_linear(l0, z, 9, 9 + self.md)[:, None]
        if prior is None:
            return self.mlp.forward_from(1, pre) + J0
        return self.mlp.forward_from(1, pre + split_linear(l0, prior, 0, 9)) + prior


class WindowEncoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.in_proj = nn.Linear(9 + c["time_dim"], c["enc_dim"])
        self.encoder = transformer(c["enc_dim"], c["enc_heads"], c["enc_ff"], 1)
        self.td = c["time_dim"]

    def forward(self, x):  # [F, W, 9] -> [F, enc]
        pe = sinusoidal(range(x.shape[1]), self.td, 64.0)
        h = split_linear(self.in_proj, x, 0, 9, bias=True) + split_linear(self.in_proj, pe, 9, 9 + self.td)
        return first_token(self.encoder, h)


def first_token(encoder, x):
    """TransformerEncoder.forward_first: the 1-layer pre-norm encoder's first token alone (its query
    against every key, the feed-forward on it only): encoder(x)[:, 0] without the other tokens."""
    layer = encoder.layers[0]
    n = layer.norm1(x)
    h = x[:, :1] + layer.self_attn(n[:, :1], n, n, need_weights=False)[0]
    h = h + layer.linear2(layer.activation(layer.linear1(layer.norm2(h))))
    return encoder.norm(h)[:, 0]


class TemporalState:
    def __init__(self, faces, state_dim):
        self.h = torch.zeros(faces, state_dim)
        self.correctives = None  # [F, W_prev, 9]
        self.encoded = None      # [F, enc] E_C(correctives) in their place, without gradients (keep_encoded)


class Temporal(nn.Module):
    """temporal_module.hpp: E_P, E_C, f_C (first layer split: state | J0 | e_P | e_C | PE(t)), Euler, W_p."""

    def __init__(self, c):
        super().__init__()
        if c["temporal_frame_input"] or c["temporal_motion_input"] or c["ode_method"] != "euler":
            raise NotImplementedError("the peer has the paper's f_C with Euler steps only")
        self.S, self.enc, self.td, self.W = 9 + c["augment"], c["enc_dim"], c["time_dim"], c["window"]
        self.reset = c["window_state"] == "reset"
        self.encode_pose, self.encode_correctives = WindowEncoder(c), WindowEncoder(c)
        self.field = MLP([self.S + 9 + 2 * self.enc + self.td] + c["fc_hidden"] + [self.S])
        self.project = nn.Linear(self.S, 9)
        self.pe = sinusoidal(range(self.W), self.td, 64.0)  # PE(t W) at each step's start t = k / W

    def initial_state(self, faces):
        s = TemporalState(faces, self.S)
        if self.reset:
            s.h = None  # window_state reset keeps no h (TemporalModule::initial_state)
        return s

    def forward(self, J, J0, state):  # J [W, F, 9] -> J + J^C; state moves on
        W, F = J.shape[0], J.shape[1]
        S, e = self.S, self.enc
        l0 = self.field.layers[0]
        e_pose = self.encode_pose(J.permute(1, 0, 2))
        e_corr = (state.encoded if state.encoded is not None else
                  self.encode_correctives(state.correctives) if state.correctives is not None else torch.zeros(F, e))
        window_part = (split_linear(l0, J0, S, S + 9, bias=True) + split_linear(l0, e_pose, S + 9, S + 9 + e)
                       + split_linear(l0, e_corr, S + 9 + e, S + 9 + 2 * e))
        time_part = split_linear(l0, self.pe, S + 9 + 2 * e, S + 9 + 2 * e + self.td)  # [W, h0]
        h = torch.zeros(F, S) if self.reset else state.h
        dt = np.float32(1.0) / np.float32(self.W)
        corr = []
        for k in range(W):
            pre = split_linear(l0, h, 0, S) + window_part + time_part[k]
            h = h + self.field.forward_from(1, pre) * float(dt)
            corr.append(self.project(h))
        correctives = torch.stack(corr, 0)  # [W, F, 9]
        state.h = None if self.reset else h  # reset: no state kept between windows (window_state)
        state.correctives, state.encoded = correctives.permute(1, 0, 2), None
        if not torch.is_grad_enabled():  # inference: keep E_C's encoding (TemporalState::keep_encoded)
            state.encoded, state.correctives = self.encode_correctives(state.correctives), None
        return J + correctives


class PoissonSolver:
    """geom/poisson_solver.hpp for one connected component: K = G^T A G with the last vertex pinned,
    solutions centred; factorized once (SuperLU), every forward and backward solve reuses it."""

    def __init__(self, V, F):
        V = np.asarray(V, dtype=np.float64)
        F = np.asarray(F, dtype=np.int64)
        nv, nf = V.shape[0], F.shape[0]
        ncomp, _ = sp.csgraph.connected_components(
            sp.coo_matrix((np.ones(3 * nf), (F.ravel(), np.roll(F, 1, axis=1).ravel())), shape=(nv, nv)), directed=False)
        if ncomp != 1:
            raise ValueError(f"the peer's Poisson solve takes one connected component, the mesh has {ncomp}")
        p = V[F]  # [F, 3 corners, 3]
        n2a = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        sq = (n2a * n2a).sum(1)
        rows, cols, vals = [], [], []
        for i in range(3):
            g = np.cross(n2a, p[:, (i + 2) % 3] - p[:, (i + 1) % 3]) / sq[:, None]  # grad phi_i [F, 3]
            for d in range(3):
                rows.append(3 * np.arange(nf) + d), cols.append(F[:, i]), vals.append(g[:, d])
        G = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(3 * nf, nv))
        area = 0.5 * np.sqrt(sq)
        self.GtA = (G.T @ sp.diags(np.repeat(area, 3))).tocsr()  # [V, 3F]
        self.AG = self.GtA.T.tocsr()
        K = (self.GtA @ G).tocsc()
        self.lu = spla.splu(K[:-1, :-1].tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                            options=dict(SymmetricMode=True))
        self.nv, self.nf, self.G, self.area = nv, nf, G, area

    def solve(self, J):  # J [W, F, 3, 3] (numpy float64) -> X [W, V, 3], centred
        W = J.shape[0]
        M = J.transpose(1, 3, 0, 2).reshape(3 * self.nf, 3 * W)  # [3f + d, 3t + c] = J[t, f, c, d]
        x = np.zeros((self.nv, 3 * W))
        x[:-1] = self.lu.solve(np.ascontiguousarray((self.GtA @ M)[:-1]))  # the last vertex pinned at 0
        x -= x.mean(0, keepdims=True)
        return x.reshape(self.nv, W, 3).transpose(1, 0, 2)

    def solve_adjoint(self, gX):  # the transpose of solve: gX [W, V, 3] -> gJ [W, F, 3, 3]
        W = gX.shape[0]
        g = gX.transpose(1, 0, 2).reshape(self.nv, 3 * W)
        g = g - g.mean(0, keepdims=True)
        y = np.zeros_like(g)
        y[:-1] = self.lu.solve(np.ascontiguousarray(g[:-1]))
        return (self.AG @ y).reshape(self.nf, 3, W, 3).transpose(2, 0, 3, 1)


class PoissonFn(torch.autograd.Function):
    @staticmethod
    def forward(ctx, J, solver):
        ctx.solver = solver
        X = solver.solve(J.detach().numpy().astype(np.float64))
        return torch.from_numpy(X.astype(np.float32))

    @staticmethod
    def backward(ctx, gX):
        gJ = ctx.solver.solve_adjoint(gX.detach().numpy().astype(np.float64))
        return torch.from_numpy(np.ascontiguousarray(gJ).astype(np.float32)), None


def poisson_solve(solver, J):  # J [W, F, 3, 3] -> X [W, V, 3]
    return PoissonFn.apply(J, solver)


class SmfTorch(nn.Module):
    def __init__(self, c):
        super().__init__()
        if c["corrective_frame"] != "world":
            raise NotImplementedError("the peer has no local corrective frame")
        self.c = c
        self.codes = KineticCodes(c) if c["use_kinetic_codes"] else None
        self.features = PointNet(c)
        self.deformation = Deformation(c)
        self.temporal = Temporal(c) if c["use_temporal"] else None

    @staticmethod
    def peer_name(name, rows_of):
        """A C++ parameter name -> (this model's name, rows): q, k, v are row blocks of in_proj."""
        t = name.replace("features.global.", "features.global_.").replace(".attn.out_proj.", ".self_attn.out_proj.")
        for i, q in enumerate(("q_proj", "k_proj", "v_proj")):
            if f".attn.{q}." in t:
                return t.replace(f".attn.{q}.", ".self_attn.in_proj_"), slice(i * rows_of, (i + 1) * rows_of)
        return t, slice(None)

    def load_smf_parameters(self, pdir):
        """The C++ model's named_parameters() (param/<name>.npy) into this model; every one is used."""
        mine = dict(self.named_parameters())
        done = set()
        for fname in sorted(os.listdir(pdir)):
            name = fname[:-4]
            if name.startswith("skin_weights."):
                continue  # applied once per mesh on the C++ side: its result is in face_inputs
            value = torch.from_numpy(np.load(os.path.join(pdir, fname)))
            t, rows = self.peer_name(name, value.shape[0])
            if t not in mine:
                raise KeyError(f"C++ parameter {name} has no place in the peer ({t})")
            with torch.no_grad():
                mine[t][rows].copy_(value)
            done.add(t)
        missing = set(mine) - done
        if missing:
            raise KeyError(f"peer parameters not set from the C++ model: {sorted(missing)}")

    def displacements(self, gamma, rest_keypoints):  # gamma [T, K, D] -> [T, K*D], model.displacements
        T_ = gamma.shape[0]
        g = gamma.reshape(T_, -1)
        if self.c["displacement_origin"] == "first_frame":
            return g - g[0:1]
        if self.c["keypoint_dim"] != 3:
            raise NotImplementedError("displacements from the rest pose with 2D keypoints")
        rest = torch.from_numpy(rest_keypoints.astype(np.float32)).reshape(-1)
        origin = rest + (g[0, :3] - rest[:3]).repeat(rest.shape[0] // 3)
        return g - origin[None]

    def motion_codes(self, gamma, rest_keypoints):
        d = self.displacements(gamma, rest_keypoints)
        return self.codes.encode_sequence(d) if self.codes is not None else d

    def gate_correction(self, J, prior, J0):  # smf_model.hpp rest gate
        if not (self.c["rest_gate"] > 0) or prior is None:
            return J
        d2 = ((prior.double() - J0.double()[None]) ** 2).sum(-1, keepdim=True)
        g = (d2 / (d2 + self.c["rest_gate"] ** 2)).float()
        return prior + g * (J - prior)

    def forward_window(self, inp, mf, z, state, prior=None):  # smf_model.hpp forward_window
        C, mesh_part = mf
        J = self.deformation(mesh_part, inp.J0, z, prior)
        if self.temporal is not None:
            J = self.temporal(J, inp.J0, state)
        J = self.gate_correction(J, prior, inp.J0)
        W, F = J.shape[0], J.shape[1]
        return J, poisson_solve(inp.solver, J.reshape(W, F, 3, 3))

    def mesh_features(self, inp):
        C = self.features(inp.face_inputs)
        return C, self.deformation.mesh_part(inp.J0, C)


class MeshInputs:
    """What peer_smf export wrote of the target (model/mesh_inputs.hpp), and the peer's own solver."""

    def __init__(self, d):
        self.V, self.F = np.load(f"{d}/V.npy"), np.load(f"{d}/F.npy")
        self.face_inputs = torch.from_numpy(np.load(f"{d}/face_inputs.npy"))
        self.J0 = torch.from_numpy(np.load(f"{d}/J0.npy"))
        self.bases = torch.from_numpy(np.load(f"{d}/bases.npy"))
        self.meta = json.load(open(f"{d}/meta.json"))
        self.scale = self.meta["scale"]
        self.rest_keypoints = np.load(f"{d}/rest_keypoints.npy")
        faces, off = np.load(f"{d}/ann_faces.npy"), np.load(f"{d}/ann_offsets.npy")
        # placement.hpp: the anchor = 1/K sum_k mean over keypoint k's faces of their centroids
        self.anchor = np.zeros(self.V.shape[0])
        K = len(off) - 1
        for k in range(K):
            fs = faces[off[k]:off[k + 1]]
            np.add.at(self.anchor, self.F[fs].ravel(), 1.0 / (3.0 * len(fs) * K))
        self.gamma = torch.from_numpy(np.load(f"{d}/gamma.npy"))
        self.prior = torch.from_numpy(np.load(f"{d}/prior.npy")) if os.path.exists(f"{d}/prior.npy") else None
        self.solver = PoissonSolver(self.V, self.F)


class StreamingTorch:
    """streaming_inference.hpp: f_D and the temporal module per face chunk, windows of W frames in
    two cross-faded chains (or one), one Poisson solve per window (or half window), placement."""

    def __init__(self, model, inp, face_chunk=512, cross_fade=True):
        self.m, self.inp, self.c = model, inp, model.c
        self.cross_fade = cross_fade and model.temporal is not None and self.c["window"] >= 2 and self.c["window"] % 2 == 0
        F = inp.J0.shape[0]
        C, _ = model.mesh_features(inp)
        self.chunks = [(b, min(b + face_chunk, F)) for b in range(0, F, face_chunk)]
        self.C = [C[b:e] for b, e in self.chunks]  # f_D's per-face part is taken again per block, as smf does
        self.fd_rows = (1 << 20) // max(self.c["fd_hidden"])  # InferenceOptions::fd_rows 0: 4 MB per activation
        self.J0 = [inp.J0[b:e] for b, e in self.chunks]
        self.F = F

    def states(self):
        return [self.m.temporal.initial_state(e - b) for b, e in self.chunks] if self.m.temporal is not None else []

    def deform(self, z, start, w):  # [w, F, 9], the prior of those frames (or None)
        prior = self.inp.prior[start:start + w] if self.inp.prior is not None else None
        out = []
        for i, (b, e) in enumerate(self.chunks):
            step = max(1, self.fd_rows // (e - b))  # InferenceOptions::fd_rows: frames per f_D pass
            part = self.m.deformation.mesh_part(self.J0[i], self.C[i])
            out.append(torch.cat([self.m.deformation(part, self.J0[i], z[start + t:start + min(t + step, w)],
                                                     prior[t:t + step, b:e] if prior is not None else None)
                                  for t in range(0, w, step)], 0))
        return torch.cat(out, 1), prior

    def temporal_chunks(self, J, chain):  # the correctives J^C [w, F, 9] of the window J
        return torch.cat([self.m.temporal(J[:, b:e], self.J0[i], chain[i]) - J[:, b:e]
                          for i, (b, e) in enumerate(self.chunks)], 1)

    def run(self, gamma, sink):
        with torch.inference_mode():
            z = self.m.motion_codes(gamma, self.inp.rest_keypoints)
            self.g = gamma.reshape(gamma.shape[0], -1).numpy().astype(np.float64)
            self.smoothed = None
            n, Wn = gamma.shape[0], self.c["window"]
            if self.cross_fade:
                return self.run_cross_faded(z, n, sink)
            state = self.states()
            for start in range(0, n, Wn):
                w = min(Wn, n - start)
                J, prior = self.deform(z, start, w)
                if self.m.temporal is not None:
                    J = J + self.temporal_chunks(J, state)
                self.emit(J, prior, start, sink)

    def run_cross_faded(self, z, n, sink):
        H = self.c["window"] // 2
        blocks = (n + H - 1) // H
        state = [self.states(), self.states()]

        def block(b):
            J, prior = self.deform(z, b * H, min(H, n - b * H))
            return {"start": b * H, "J": J, "prior": prior, "corr": torch.zeros_like(J), "weight": torch.zeros(J.shape[0])}

        def window(a, b):
            la, lb = a["J"].shape[0], b["J"].shape[0] if b is not None else 0
            J = torch.cat([a["J"], b["J"]], 0) if b is not None else a["J"]
            u = torch.arange(la + lb, dtype=torch.float32)
            w = torch.minimum(u + 0.5, 2 * H - u - 0.5) / H
            Cw = self.temporal_chunks(J, state[(a["start"] // H) % 2]) * w[:, None, None]
            a["corr"] += Cw[:la]
            a["weight"] += w[:la]
            if b is not None:
                b["corr"] += Cw[la:]
                b["weight"] += w[la:]

        def finish(k):
            self.emit(k["J"] + k["corr"] / k["weight"][:, None, None], k["prior"], k["start"], sink)

        prev = block(0)
        for b in range(1, blocks):
            cur = block(b)
            window(prev, cur)
            finish(prev)
            prev = cur
        window(prev, None)
        finish(prev)

    def emit(self, J, prior, start, sink):
        w = J.shape[0]
        Jg = self.m.gate_correction(J, prior, self.inp.J0)
        a = self.c["corrective_smoothing"]
        if a > 0:  # c_s(t) = a c_s(t-1) + (1 - a) c(t) on the correction over the prior
            out = torch.empty_like(Jg)
            if self.smoothed is None:
                self.smoothed = Jg[0] - prior[0]
            for t in range(w):
                self.smoothed = a * self.smoothed + (1 - a) * (Jg[t] - prior[t])
                out[t] = prior[t] + self.smoothed
            Jg = out
        X = self.inp.solver.solve(Jg.reshape(w, self.F, 3, 3).numpy().astype(np.float64))  # [w, V, 3]
        D = self.c["keypoint_dim"]
        for t in range(w):
            target = self.g[start + t].reshape(-1, D).mean(0)
            if D == 2:
                target = np.array([target[0], target[1], self.inp.anchor @ self.inp.V[:, 2]])
            tau = target - self.inp.anchor @ X[t]
            sink(start + t, (X[t] + tau) / self.inp.scale)


def window_loss(model, inp, z, Xgt, Jgt):
    """bench_train_step's window_loss: mesh features, one window, smf_loss (losses.hpp)."""
    mf = model.mesh_features(inp)
    state = model.temporal.initial_state(inp.J0.shape[0]) if model.temporal is not None else None
    J, X = model.forward_window(inp, mf, z, state)
    W, F = J.shape[0], J.shape[1]
    vertex = Fn.mse_loss(X, Xgt - Xgt.mean(1, keepdim=True)) * 3
    Dj = (J - Jgt).reshape(W, F, 3, 3).permute(1, 0, 2, 3).reshape(F, 3 * W, 3)
    jac = (Dj @ inp.bases).pow(2).sum() / (W * F)
    return vertex + jac * model.c["jacobian_weight"]


def load(d):
    inp = MeshInputs(d)
    model = SmfTorch(inp.meta["smf"])
    model.load_smf_parameters(f"{d}/param")
    return model, inp


def diff(name, mine, theirs, rows):
    mine, theirs = np.asarray(mine, dtype=np.float64), np.asarray(theirs, dtype=np.float64)
    d = np.abs(mine - theirs).max()
    rows.append((name, str(theirs.shape), d, np.abs(theirs).max()))
    return d


def check(args):
    model, inp = load(args.dir)
    d, rows = args.dir, []
    with torch.no_grad():
        z = model.motion_codes(inp.gamma, inp.rest_keypoints)
        diff("Kinetic Codes z", z, np.load(f"{d}/out_codes.npy"), rows)
        mf = model.mesh_features(inp)
        diff("PointNet C", mf[0], np.load(f"{d}/out_C.npy"), rows)
        W = min(model.c["window"], inp.gamma.shape[0])
        state = model.temporal.initial_state(inp.J0.shape[0]) if model.temporal is not None else None
        zc = torch.from_numpy(np.load(f"{d}/out_codes.npy"))[:W]  # the C++ codes: each stage on the same input
        J, X = model.forward_window(inp, mf, zc, state, inp.prior[:W] if inp.prior is not None else None)
        diff(f"window J before Poisson [0, {W})", J, np.load(f"{d}/out_window_J.npy"), rows)
        diff(f"window X after Poisson [0, {W})", X, np.load(f"{d}/out_window_X.npy"), rows)
    for name, cross in (("xfade", True), ("chain", False)):
        frames = []
        StreamingTorch(model, inp, inp.meta["face_chunk"], cross).run(inp.gamma, lambda t, V: frames.append(V))
        diff(f"streamed frames ({'cross-faded' if cross else 'one chain'}, {len(frames)})", np.stack(frames),
             np.load(f"{d}/out_stream_{name}.npy"), rows)
    if os.path.exists(f"{d}/train_loss.npy"):
        model.zero_grad(set_to_none=True)
        loss = window_loss(model, inp, *(torch.from_numpy(np.load(f"{d}/train_{k}.npy")) for k in "zXJ"))
        loss.backward()
        diff("training loss", [loss.item()], np.load(f"{d}/train_loss.npy"), rows)
        worst, kbias = (0.0, ""), 0.0
        mine = dict(model.named_parameters())
        for f in sorted(os.listdir(f"{d}/grad")):
            name = f[:-4]
            g = np.load(f"{d}/grad/{f}")
            t, sel = model.peer_name(name, g.shape[0])
            gt = mine[t].grad[sel].numpy() if mine[t].grad is not None else np.zeros_like(g)
            if ".attn.k_proj.bias" in name:  # softmax ignores a key bias: its gradient is 0 up to rounding
                kbias = max(kbias, np.abs(g).max(), np.abs(gt).max())
                continue
            worst = max(worst, (np.abs(gt - g).max() / max(np.abs(g).max(), 1e-12), name))
        rows.append((f"gradients, worst of {len(os.listdir(f'{d}/grad'))} tensors: max|diff| / max|grad| ({worst[1]})", "", worst[0], 1.0))
        rows.append(("key-bias gradients (0 in exact arithmetic): max |value|", "", kbias, 0.0))
    print(f"{'what':64s} {'shape':16s} {'max |diff|':>11s} {'max |C++|':>10s}")
    for name, shape, dd, mx in rows:
        print(f"{name:64s} {shape:16s} {dd:11.3e} {mx:10.3g}")
    return rows


def timed(fn, reps, warmup=1):
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return sorted(ts)[len(ts) // 2]


def infer(args):
    base = peak_mb()
    model, inp = load(args.dir)
    model.eval()
    t0 = time.perf_counter()
    with torch.inference_mode():
        s = StreamingTorch(model, inp, inp.meta["face_chunk"], not args.one_chain)
    prep = time.perf_counter() - t0
    acc = [0.0]
    n = inp.gamma.shape[0]
    sec = timed(lambda: s.run(inp.gamma, lambda t, V: acc.__setitem__(0, acc[0] + V[0, 0])), args.reps)
    c = model.c
    print(f"RESULT mode=infer impl=torch faces={inp.F.shape[0]} frames={n} fps={n / sec:.3f} prep_s={prep:.2f} "
          f"peak_mb={peak_mb():.1f} import_mb={base:.1f} threads={torch.get_num_threads()} fd={c['fd_hidden']} "
          f"checksum={acc[0]:.4g}".replace(", ", ","))


def train(args):
    base = peak_mb()
    model, inp = load(args.dir)
    z, Xgt, Jgt = (torch.from_numpy(np.load(f"{args.dir}/train_{k}.npy")) for k in "zXJ")
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    last = [0.0]

    def step():
        opt.zero_grad(set_to_none=True)
        loss = window_loss(model, inp, z, Xgt, Jgt)
        last[0] = loss.item()
        loss.backward()
        opt.step()

    sec = timed(step, args.reps)
    print(f"RESULT mode=train impl=torch faces={inp.F.shape[0]} window={model.c['window']} step_ms={1e3 * sec:.1f} "
          f"loss={last[0]:.6g} peak_mb={peak_mb():.1f} import_mb={base:.1f} threads={torch.get_num_threads()}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["check", "infer", "train"])
    ap.add_argument("dir")
    ap.add_argument("--reps", type=int, default=None)
    ap.add_argument("--threads", type=int, default=int(os.environ.get("OMP_NUM_THREADS", "2")))
    ap.add_argument("--one-chain", action="store_true", help="infer: one chain of temporal windows, not cross-faded")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    if args.mode == "check":
        check(args)
    elif args.mode == "infer":
        args.reps = args.reps or 3
        infer(args)
    else:
        args.reps = args.reps or 5
        train(args)


if __name__ == "__main__":
    main()
