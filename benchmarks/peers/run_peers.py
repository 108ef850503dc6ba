#!/usr/bin/python3
"""smf against its PyTorch peer (smf_torch.py), measured in one run: frames/s of streaming inference
(default and fast presets, bench_inference's 30k-face torus, one 32-frame motion), ms per training
step (bench_train_step's 2k-face torus, one 32-frame window, forward + backward + Adam) and each
process's peak resident set, with the ratios smf / PyTorch.

  /usr/bin/python3 benchmarks/peers/run_peers.py [--rounds 3] [--threads 2] [--build /work/build_peer]
                                                 [--out eval/speed/peers.md] [--no-build]
  /usr/bin/python3 benchmarks/peers/run_peers.py --check [--out eval/speed/peers_check.md]
      the equivalence check instead: the same weights in both, the outputs compared (smf_torch.py check)
      for a random default and fast model (every parameter perturbed, so the zero-initialized output
      layers count) on a 2k-face torus, with a training step's loss and gradients, and for the bundled
      models/smf_3d.smfc on out/character (the main job's generated character: bash scripts/run.sh)

Each figure is one process (the same weights in both: peer_smf export --noise 0 writes the C++
model's initial parameters and the target's inputs for the PyTorch side); C++ and PyTorch are run
back to back, interleaved round by round (the order swapped every round), so a change of the
machine's load hits both; each process reports the median of its repeats, the table the median over
rounds. The load average is recorded before every measurement. Never part of the tests.
"""
import argparse
import datetime
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PY = "/usr/bin/python3"  # Debian's: python3-torch, python3-scipy, numpy


def sh(cmd, env=None):
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout[-4000:]}")
    return r.stdout


def loadavg():
    return " ".join(open("/proc/loadavg").read().split()[:3])


def result(out):
    line = [l for l in out.splitlines() if l.startswith("RESULT ")][-1]
    return dict(kv.split("=", 1) for kv in line.split()[1:])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--faces", type=int, default=30000)
    ap.add_argument("--train-faces", type=int, default=2000)
    ap.add_argument("--build", default="/work/build_peer")
    ap.add_argument("--work", default="/tmp/smf_peers")
    ap.add_argument("--out", default=os.path.join(ROOT, "eval/speed/peers.md"))
    ap.add_argument("--no-build", action="store_true")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    if args.check and args.out == ap.get_default("out"):
        args.out = os.path.join(ROOT, "eval/speed/peers_check.md")
    if not args.no_build:
        sh(["cmake", "-S", ROOT, "-B", args.build, "-DCMAKE_BUILD_TYPE=Release", "-DSMF_BUILD_BENCHMARKS=ON",
            "-DSMF_BUILD_TESTS=OFF", "-DSMF_BUILD_EXAMPLES=OFF"])
        sh(["cmake", "--build", args.build, "-j2", "--target", "peer_smf"])
    exe = os.path.join(args.build, "benchmarks/peers/peer_smf")
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    torch_py = [PY, os.path.join(HERE, "smf_torch.py")]
    if args.check:
        return check(args, exe, env, torch_py)

    jobs = []  # (label, C++ command, PyTorch command, metric)
    for preset in ("default", "fast"):
        d = f"{args.work}/infer_{preset}_{args.faces}"
        sh([exe, "export", "--out", d, "--preset", preset, "--noise", "0", "--faces", str(args.faces), "--frames", "32"], env)
        jobs.append((f"inference {preset}, {args.faces // 1000}k faces (frames/s)",
                     [exe, "infer", "--preset", preset, "--faces", str(args.faces), "--frames", "32"],
                     torch_py + ["infer", d, "--reps", "3", "--threads", str(args.threads)], "fps"))
    for preset in ("default", "fast"):
        d = f"{args.work}/train_{preset}_{args.train_faces}"
        sh([exe, "export", "--out", d, "--preset", preset, "--noise", "0", "--faces", str(args.train_faces),
            "--train-mesh", "1", "--train", "1", "--frames", "32"], env)
        jobs.append((f"training step {preset}, {args.train_faces // 1000}k faces (ms)",
                     [exe, "train", "--preset", preset, "--faces", str(args.train_faces), "--reps", "5"],
                     torch_py + ["train", d, "--reps", "5", "--threads", str(args.threads)], "step_ms"))

    runs = {j[0]: {"smf": [], "torch": []} for j in jobs}
    log = []
    for r in range(args.rounds):
        for label, cpp, py, metric in jobs:
            order = [("smf", cpp), ("torch", py)] if r % 2 == 0 else [("torch", py), ("smf", cpp)]
            for impl, cmd in order:
                la = loadavg()
                out = sh(cmd, env)
                res = result(out)
                if impl == "smf" and metric == "fps":  # bench_inference's speed() line
                    res["fps"] = re.search(r"\|\s*([\d.]+) frames/s wall", out).group(1)
                v, mb = float(res[metric]), float(res["peak_mb"])
                runs[label][impl].append((v, mb, la))
                log.append(f"round {r + 1} {impl:5s} {label}: {v:.3f}, peak {mb:.1f} MB (load average before: {la})")
                print(log[-1], flush=True)

    rows = []
    for label, _, _, metric in jobs:
        s, t = runs[label]["smf"], runs[label]["torch"]
        vs, vt = statistics.median(x[0] for x in s), statistics.median(x[0] for x in t)
        ms, mt = statistics.median(x[1] for x in s), statistics.median(x[1] for x in t)
        speed = vs / vt if metric == "fps" else vt / vs  # > 1: smf faster
        # per round ratios (each pair measured back to back)
        per = [(a[0] / b[0] if metric == "fps" else b[0] / a[0]) for a, b in zip(s, t)]
        rows.append((label, vs, vt, speed, min(per), max(per), ms, mt, ms / mt))

    import torch  # versions for the record
    lscpu = sh(["lscpu"])
    model = re.search(r"Model name:\s*(.*)", lscpu).group(1).strip()
    cpus = re.search(r"^CPU\(s\):\s*(\d+)", lscpu, re.M).group(1)
    avx = " ".join(f for f in ("avx2", "avx512f", "avx512_bf16") if f in lscpu)
    blas = os.path.realpath("/usr/lib/x86_64-linux-gnu/libblas.so.3")
    lines = [
        "# smf against its PyTorch peer, measured in one run",
        "",
        f"{datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}; {model}, {cpus} CPUs ({avx}); "
        f"OMP_NUM_THREADS={args.threads} and torch.set_num_threads({args.threads}); PyTorch {torch.__version__} "
        f"(Debian python3-torch, BLAS {blas}); {args.rounds} rounds, C++ and PyTorch back to back, "
        "the order swapped every round.",
        "",
        "Command: `/usr/bin/python3 benchmarks/peers/run_peers.py " + " ".join(sys.argv[1:]) + "`",
        "",
        "The machine is shared with other engineers' builds and runs: the load averages before each",
        "measurement are listed below; only the ratios of pairs measured back to back mean much.",
        "",
        "| what | smf | PyTorch | smf speed / PyTorch (per-round range) | smf peak MB | PyTorch peak MB | memory smf / PyTorch |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, vs, vt, sp, lo, hi, ms, mt, mr in rows:
        lines.append(f"| {label} | {vs:.2f} | {vt:.2f} | {sp:.2f}x ({lo:.2f}-{hi:.2f}) | {ms:.0f} | {mt:.0f} | {mr:.2f} |")
    lines += ["", "Every measurement (medians of the repeats inside each process):", "", "```"] + log + ["```", ""]
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


def check(args, exe, env, torch_py):
    cases = [(f"random `{p}` preset (parameters + N(0, 0.02^2)), bench_inference's torus of 2k faces, 64 frames; "
              "one training step (loss, gradients)",
              ["--preset", p, "--noise", "0.02", "--faces", "2000", "--train", "1"], f"{args.work}/check_{p}") for p in ("default", "fast")]
    mesh, ann = os.path.join(ROOT, "out/character/rest.obj"), os.path.join(ROOT, "out/character/annotation.json")
    if os.path.exists(mesh):
        cases.append(("the bundled models/smf_3d.smfc (fast sizes, skinning prior with learned weights, rest gate, corrective "
                      "smoothing 0.9, window_state reset) on out/character (1.5k faces), 64 frames",
                      ["--checkpoint", os.path.join(ROOT, "models/smf_3d.smfc"), "--mesh", mesh, "--annotation", ann],
                      f"{args.work}/check_bundled"))
    lines = ["# The PyTorch peer computes what smf computes", "",
             f"{datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}. Command: `/usr/bin/python3 benchmarks/peers/run_peers.py "
             + " ".join(sys.argv[1:]) + "`", "",
             "`peer_smf export` writes the C++ model's parameters, the target's network inputs and a walking motion, and what",
             "smf computes on them; `smf_torch.py check` loads the same parameters into the PyTorch model and compares, stage",
             "by stage (each stage on the C++ side's input, so errors do not compound: the window's Jacobians from the C++",
             "codes) and end to end (the streamed frames from the keypoints, as `transfer` writes them: codes, f_D, the",
             "temporal module, Poisson, placement, in the target's units). All in float32 (the Poisson solves in float64 on",
             "both sides). The skinning prior's Jacobians J^S and the learned skinning weights (computed once per mesh into",
             "the per-face inputs) come from the C++ side: geometry, not network.", ""]
    for title, extra, d in cases:
        sh([exe, "export", "--out", d, "--frames", "64", "--outputs", "1"] + extra, env)
        out = sh(torch_py + ["check", d, "--threads", str(args.threads)], env)
        lines += [f"## {title}", "", "```", out.strip(), "```", ""]
        print(lines[-4], out, flush=True)
    with open(args.out, "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
