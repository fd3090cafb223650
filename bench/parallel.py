#!/usr/bin/env python3
"""The paper's Tables 1-3 protocol for spbpm's three parallelization methods.

For each method (sync, async, semisync) and each thread count up to the cores
given, renders the scene for a fixed time and records the forward rays and
backward paths traced, the speed-up over one thread, the peak memory (the
render's maximum resident set) and the accuracy reached against a reference
made by the project's own path tracer. A second experiment renders a fixed
number of iterations with many groups at once (oversubscribed where the cores
are fewer) and compares the deposits per forward ray, the memory effect the
paper argues from: async splits the photon budget between its threads, semisync
shares its groups' maps.

Writes OUT/parallel.csv, OUT/memory.csv and OUT/parallel.svg and prints the
tables, beside the paper's 12-core figures. Runs unchanged on any core count:

    python3 bench/parallel.py                       # every core of this machine
    python3 bench/parallel.py --threads 1,2,4,8,16 --seconds 600
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = ["sync", "async", "semisync", "semisync-paper"]  # semisync-paper: the paper's map-sharing order

# The paper's Tables 1-3 (Intel Xeon 6230, 12 cores, Cornell box, 10 minutes):
# cores -> (forward rays, backward paths, speed-up).
PAPER = {
    "sync": {1: (20689305, 26788848, 1), 2: (34199691, 44482520, 1.66), 4: (53129762, 68986597, 2.57),
             8: (64440303, 83987647, 3.13), 12: (71715295, 93785374, 3.49)},
    "async": {1: (20717568, 26790396, 1), 2: (34101290, 44481495, 1.65), 4: (89476702, 72347407, 3.41),
              8: (220730378, 102960933, 7.81), 12: (315318894, 120367282, 9.17)},
    "semisync": {1: (20647944, 26859521, 1), 2: (53498805, 43273242, 2.03), 4: (120166069, 55467718, 3.7),
                 8: (220579897, 72378193, 6.17), 12: (338469540, 93121907, 9.08)},
}
PAPER_ERROR = {"sync": 0.039, "async": 0.051, "semisync": 0.026}  # after 10 minutes on 12 cores


def run(spbpm, scene, out_exr, args):
    """Renders once; returns (OUT.json as a dict, peak resident set in MiB)."""
    cmd = [spbpm, "render", scene, "-o", out_exr, "-q"] + args
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    stderr = proc.stderr.read().decode()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"parallel.py: {' '.join(cmd)} failed:\n{stderr}")
    with open(os.path.splitext(out_exr)[0] + ".json") as f:
        return json.load(f), usage.ru_maxrss / 1024.0


def error_against(spbpm, image, reference):
    out = subprocess.run([spbpm, "compare", image, reference], check=True, capture_output=True, text=True).stdout
    return float(dict(line.split() for line in out.splitlines())["relative_rms_error"])


def make_reference(spbpm, scene, out_dir, seconds, threads):
    """The path tracer's render of the scene, made once per (scene, seconds) and kept."""
    tag = os.path.splitext(os.path.basename(os.path.dirname(scene)) or "scene")[0]
    path = os.path.join(out_dir, f"reference-{tag}-pt-{int(seconds)}s.exr")
    if not os.path.exists(path):
        print(f"making the path-traced reference ({seconds:.0f} s on {threads} threads): {path}", flush=True)
        run(spbpm, scene, path, ["--integrator", "pt", "--time-limit", str(seconds), "--threads", str(threads)])
    with open(os.path.splitext(path)[0] + ".json") as f:
        return path, json.load(f)["estimated_error"]


def method_args(method, threads, groups):
    args = ["--method", method.split("-")[0], "--threads", str(threads)]
    if method.startswith("semisync"):
        args += ["--groups", str(groups if groups else threads),
                 "--map-sharing", "paper" if method.endswith("-paper") else "overlapped"]
    return args


def svg_plot(rows, path):
    """Speed-up (forward rays + backward paths, the paper's measure) and error against threads."""
    colours = {"sync": "#1f77b4", "async": "#d62728", "semisync": "#2ca02c", "semisync-paper": "#9467bd"}
    threads = sorted({r["threads"] for r in rows})
    w, h, pad = 360, 260, 45
    def panel(x0, key, title, ymax):
        out = [f'<g transform="translate({x0},0)"><text x="{w/2}" y="18" text-anchor="middle">{title}</text>',
               f'<line x1="{pad}" y1="{h-pad}" x2="{w-10}" y2="{h-pad}" stroke="black"/>',
               f'<line x1="{pad}" y1="30" x2="{pad}" y2="{h-pad}" stroke="black"/>']
        xs = lambda t: pad + (w - pad - 20) * (threads.index(t) / max(1, len(threads) - 1))
        ys = lambda v: h - pad - (h - pad - 30) * v / ymax
        for t in threads:
            out.append(f'<text x="{xs(t)}" y="{h-pad+16}" text-anchor="middle" font-size="11">{t}</text>')
        for k in range(5):
            v = ymax * k / 4
            out.append(f'<text x="{pad-4}" y="{ys(v)+4}" text-anchor="end" font-size="11">{v:.3g}</text>')
        out.append(f'<text x="{w/2}" y="{h-8}" text-anchor="middle" font-size="12">threads</text>')
        for m in METHODS:
            pts = [(r["threads"], r[key]) for r in rows if r["method"] == m]
            if not pts:
                continue
            line = " ".join(f"{xs(t):.1f},{ys(v):.1f}" for t, v in sorted(pts))
            out.append(f'<polyline points="{line}" fill="none" stroke="{colours[m]}" stroke-width="2"/>')
            for t, v in pts:
                out.append(f'<circle cx="{xs(t):.1f}" cy="{ys(v):.1f}" r="3" fill="{colours[m]}"/>')
        out.append("</g>")
        return out
    speedups = [r["speedup"] for r in rows] + [1]
    errors = [r["error"] for r in rows]
    body = panel(0, "speedup", "speed-up (forward rays + backward paths)", max(speedups) * 1.1)
    body += panel(w + 20, "error", "relative RMS error at equal time", max(errors) * 1.1)
    legend = [f'<text x="{40 + 150*i}" y="{h + 20}" fill="{colours[m]}" font-size="13">{m}</text>' for i, m in enumerate(METHODS)]
    with open(path, "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{2*w+30}" height="{h+30}" font-family="sans-serif">'
                '<rect width="100%" height="100%" fill="white"/>' + "".join(body + legend) + "</svg>\n")


def write_csv(rows, path):
    keys = list(rows[0].keys())
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")


def main():
    cores = os.cpu_count() or 1
    default_threads = sorted({1, *[t for t in (2, 4, 8, 16, 32, 64) if t <= cores], cores})
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes/cornell-box/scene.yaml"))
    p.add_argument("--spbpm", default=os.path.join(ROOT, "build/renderer/spbpm"))
    p.add_argument("--out", default=os.path.join(ROOT, "build/bench-parallel"))
    p.add_argument("--threads", default=",".join(map(str, default_threads)), help="thread counts, comma-separated")
    p.add_argument("--methods", default=",".join(METHODS))
    p.add_argument("--groups", type=int, default=0, help="semisync groups (0: one per thread)")
    p.add_argument("--seconds", type=float, default=30, help="render time of each run (the paper: 600)")
    p.add_argument("--repeats", type=int, default=1, help="runs per configuration, interleaved; medians reported")
    p.add_argument("--reference-seconds", type=float, default=300, help="path-traced reference render time")
    p.add_argument("--memory-groups", type=int, default=8, help="threads and groups of the deposits-per-ray experiment")
    p.add_argument("--memory-iterations", type=int, default=64)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    threads = [int(t) for t in a.threads.split(",")]
    methods = a.methods.split(",")
    reference, ref_error = make_reference(a.spbpm, a.scene, a.out, a.reference_seconds, max(threads))
    print(f"reference: {reference} (its own estimated error {ref_error:.4f})")

    scratch = tempfile.mkdtemp(prefix="spbpm-parallel-")
    samples = {}
    for rep in range(a.repeats):  # interleaved, so that a slow spell of the machine hits every configuration
        for t in threads:
            for m in methods:
                exr = os.path.join(scratch, f"{m}-{t}-{rep}.exr")
                stats, rss = run(a.spbpm, a.scene, exr, method_args(m, t, a.groups) + ["--time-limit", str(a.seconds)])
                e = error_against(a.spbpm, exr, reference)
                samples.setdefault((m, t), []).append((stats, rss, e))
                print(f"  {m:14s} {t:3d} threads: {stats['forward_rays']:>12d} forward rays, error {e:.4f}", flush=True)

    def median(values):
        v = sorted(values)
        return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])

    rows = []
    for m in methods:
        for t in threads:
            runs = samples[(m, t)]
            s = runs[0][0]
            fwd = median([r[0]["forward_rays"] / r[0]["seconds"] for r in runs]) * a.seconds
            bwd = median([r[0]["backward_paths"] / r[0]["seconds"] for r in runs]) * a.seconds
            err = median([r[2] for r in runs])
            rows.append({"method": m, "threads": t, "groups": s["parallel"]["groups"], "seconds": a.seconds,
                         "forward_rays": int(fwd), "backward_paths": int(bwd),
                         "deposits_per_ray": median([r[0]["deposits"] / max(1, r[0]["forward_rays"]) for r in runs]),
                         "peak_rss_mib": median([r[1] for r in runs]), "error": err,
                         "error_less_reference": max(0.0, err * err - ref_error * ref_error) ** 0.5,
                         "close_wait_rays": s["parallel"]["close_wait_rays"],
                         "waiting_seconds": s["time_split"]["waiting"]})
    for r in rows:
        base = next(b for b in rows if b["method"] == r["method"] and b["threads"] == min(threads))
        r["forward_speedup"] = r["forward_rays"] / base["forward_rays"]
        r["speedup"] = (r["forward_rays"] + r["backward_paths"]) / (base["forward_rays"] + base["backward_paths"])
    write_csv(rows, os.path.join(a.out, "parallel.csv"))
    svg_plot(rows, os.path.join(a.out, "parallel.svg"))

    print(f"\n{a.seconds:.0f} s per run, {os.path.basename(os.path.dirname(a.scene))}, {cores} cores here; "
          "paper: 600 s on 12 cores")
    print(f"{'method':14s} {'threads':>7s} {'forward rays':>13s} {'backward paths':>14s} {'speed-up':>8s} "
          f"{'fwd x':>6s} {'deposits/ray':>12s} {'peak MiB':>8s} {'error':>7s} | paper: {'speed-up':>8s}")
    for r in rows:
        paper = PAPER.get(r["method"].split("-")[0], {}).get(r["threads"])
        paper_text = f"{paper[2]:8.2f}" if paper else f"{'':8s}"
        print(f"{r['method']:14s} {r['threads']:7d} {r['forward_rays']:13d} {r['backward_paths']:14d} "
              f"{r['speedup']:8.2f} {r['forward_speedup']:6.2f} {r['deposits_per_ray']:12.3f} {r['peak_rss_mib']:8.0f} "
              f"{r['error']:7.4f} | {paper_text}")
    print("paper's errors after 10 minutes on 12 cores: " + ", ".join(f"{m} {e:.1%}" for m, e in PAPER_ERROR.items()))

    # The memory effect: equal iterations (so equal radii), many groups at once.
    g = a.memory_groups
    memory = []
    for m in methods:
        exr = os.path.join(scratch, f"memory-{m}.exr")
        stats, rss = run(a.spbpm, a.scene, exr, method_args(m, g, g) + ["--iterations", str(a.memory_iterations),
                                                                       "--time-limit", "1e9"])
        memory.append({"method": m, "threads": g, "groups": stats["parallel"]["groups"],
                       "iterations": stats["iterations"], "forward_rays": stats["forward_rays"],
                       "deposits": stats["deposits"], "deposits_per_ray": stats["deposits"] / max(1, stats["forward_rays"]),
                       "shared_processings": stats["parallel"]["shared_processings"],
                       "close_wait_rays": stats["parallel"]["close_wait_rays"], "peak_rss_mib": rss})
    sync = next((r for r in memory if r["method"] == "sync"), None)
    for r in memory:
        r["relative_to_sync"] = r["deposits_per_ray"] / sync["deposits_per_ray"] if sync else float("nan")
    write_csv(memory, os.path.join(a.out, "memory.csv"))
    print(f"\ndeposits per forward ray, {g} threads and {g} groups on {cores} cores, {a.memory_iterations} iterations each")
    print(f"{'method':14s} {'deposits/ray':>12s} {'vs sync':>8s} {'shared':>12s} {'close-wait':>10s} {'peak MiB':>8s}")
    for r in memory:
        print(f"{r['method']:14s} {r['deposits_per_ray']:12.3f} {r['relative_to_sync']:8.2f} "
              f"{r['shared_processings']:12d} {r['close_wait_rays']:10d} {r['peak_rss_mib']:8.0f}")
    print(f"\nwrote {a.out}/parallel.csv, memory.csv, parallel.svg")


if __name__ == "__main__":
    main()
