#!/usr/bin/env python3
"""Paths against photons at equal time: spbpm's three estimators and Mitsuba 3.

Renders each project scene for the same wall-clock time with `spbpm` (the
paper's SPBPM), `spbpm-mis` (paths and photons under MIS, with its technique
budget) and `pt` (spbpm's path tracer), and, where Mitsuba 3 is installed
(pip install mitsuba; its LLVM variant needs libLLVM-19), with Mitsuba's own
path tracer (`path`, `volpath` in media) on the same scene, converted by
bench/references/make_reference.py. For each it prints

  error     the spec's accuracy metric against tests/references/SCENE.exr, the
            reference's own noise (its JSON's estimated_error) removed in quadrature,
            brought to the scene's time T along the render's own fit (Mitsuba's
            passes end near T, not at it): error (seconds / T)^exponent
  ratios    of spbpm-mis's error to each of the others'
  exponent  k of a fit error ~ t^-k over the render's history from T/8 to T
            (spbpm's renders record their true error with --reference; Mitsuba's
            renders in passes whose running mean is measured after each)
  est/true  the render's own error estimate over its true error
  shares    spbpm-mis: the share of the light beyond the photons' direct light
            that merges brought (OUT.json techniques.merged_share), and the forward
            rays and continuation its budget chose for its first and last iterations

and writes OUT/techniques.csv. A render already in OUT for the same scene,
estimator and time is read back, not rendered again (--fresh renders all), so
that a stopped bench goes on where it was. A scene that Mitsuba cannot load
(a VDB grid needs python3-openvdb for /usr/bin/python3) gets no Mitsuba row, and
the bench goes on. Compare figures within one run only: machines differ
(Mitsuba runs 3x slower on some). Examples:

    python3 bench/techniques.py                          # 60 s surfaces, 120 s media
    python3 bench/techniques.py --scenes cornell-box --surface-seconds 600
    python3 bench/techniques.py --surface-seconds 10 --media-seconds 10 --no-mitsuba
    python3 bench/techniques.py --scenes cornell-box --sampler stratified --mitsuba-sampler multijitter

spbpm's renders take --sampler (render.sampler: independent, the default, or
stratified); Mitsuba's its default `independent` sampler unless --mitsuba-sampler
names another (each of its ~16 passes is then stratified on its own).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench", "references"))
SCENES = {"cornell-box": "surface", "cornell-caustics": "surface", "fog-box": "media", "smoke": "media"}
ESTIMATORS = ["spbpm", "spbpm-mis", "pt"]
LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"


def without_reference_noise(error, reference_noise):
    """The error against the exact image, from the error against a noisy reference."""
    return math.sqrt(max(error * error - reference_noise * reference_noise, 0.0))


def fit_exponent(points, seconds):
    """k of error ~ t^-k, least squares in log-log over the points from seconds / 8 on."""
    pts = [(math.log(t), math.log(e)) for t, e in points if t >= seconds / 8 and e > 0]
    if len(pts) < 3:
        return float("nan")
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return -sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx > 0 else float("nan")


def compare(spbpm, image, reference):
    out = subprocess.run([spbpm, "compare", image, reference], check=True, capture_output=True, text=True).stdout
    return float(dict(line.split() for line in out.splitlines())["relative_rms_error"])


def labelled(name, sampler):
    """An estimator's row name: ESTIMATOR, or ESTIMATOR-SAMPLER for a sampler other than independent."""
    return name if sampler == "independent" else f"{name}-{sampler}"


def render_spbpm(args, scene, estimator, seconds, noise):
    """One spbpm render; returns its row."""
    scene_file = os.path.join(ROOT, "scenes", scene, "scene.yaml")
    reference = os.path.join(ROOT, "tests", "references", scene + ".exr")
    image = os.path.join(args.out, f"{scene}_{labelled(estimator, args.sampler)}_{seconds:g}s.exr")
    cmd = [args.spbpm, "render", scene_file, "-o", image, "-q", "--integrator", estimator, "--time-limit", str(seconds),
           "--threads", str(args.threads), "--reference", reference, "--sampler", args.sampler]
    if args.fresh or not os.path.exists(os.path.splitext(image)[0] + ".json"):
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.splitext(image)[0] + ".json") as f:
        record = json.load(f)
    error = without_reference_noise(compare(args.spbpm, image, reference), noise)
    history = [(h["seconds"], without_reference_noise(h["reference_error"], noise))
               for h in record["history"] if "reference_error" in h]
    row = {"scene": scene, "estimator": labelled(estimator, args.sampler), "seconds": record["seconds"], "iterations": record["iterations"],
           "error": error, "exponent": fit_exponent(history, seconds),
           "est_over_true": (record["estimated_error"] or float("nan")) / error if error > 0 else float("nan")}
    t = record.get("techniques", {})
    if estimator == "spbpm-mis":
        row["merged_share"] = t.get("merged_share")
        for when in ("first", "last"):
            mix = t.get(when + "_iteration")
            if mix:
                row[f"budget_{when}"] = f"n {mix['forward_rays_per_pixel']:g} q {mix['path_continuation']:g}"
    return row


def mitsuba_available():
    if not os.environ.get("DRJIT_LIBLLVM_PATH") and os.path.exists(LLVM):
        os.environ["DRJIT_LIBLLVM_PATH"] = LLVM
    try:
        import drjit as dr
        import mitsuba as mi
        mi.set_variant("llvm_ad_rgb")
        dr.zeros(mi.Float, 4).numpy()
        return True
    except Exception as e:  # noqa: BLE001 (any failure: no Mitsuba row)
        print(f"techniques.py: no Mitsuba 3 LLVM variant ({e}); its rows are left out", file=sys.stderr)
        return False


def render_mitsuba(args, scene, seconds, noise):
    """Mitsuba's row, rendered once and kept in OUT (None if it cannot render the scene)."""
    kept = os.path.join(args.out, f"{scene}_mitsuba-{args.mitsuba_sampler}_{seconds:g}s.json")
    if not args.fresh and os.path.exists(kept):
        with open(kept) as f:
            return json.load(f)
    try:
        row = render_mitsuba_now(args, scene, seconds, noise)
    except Exception as e:  # noqa: BLE001 (the scene's conversion or loading: reported, the bench goes on)
        print(f"techniques.py: Mitsuba cannot render {scene}: {e}", file=sys.stderr)
        return None
    with open(kept, "w") as f:
        json.dump(row, f)
    return row


def render_mitsuba_now(args, scene, seconds, noise):
    """Mitsuba's path tracer for `seconds` of render calls, in about 16 passes
    whose running mean is measured after each; returns its row."""
    import drjit as dr
    import mitsuba as mi
    import numpy as np
    import yaml
    import make_reference as mr

    dr.set_thread_count(args.threads)
    mi.set_log_level(mi.LogLevel.Warn)
    scene_file = os.path.join(ROOT, "scenes", scene, "scene.yaml")
    with open(scene_file) as f:
        description = yaml.safe_load(f)
    scene_dir = os.path.dirname(scene_file)
    mi.file_resolver().prepend(scene_dir)
    depth = int((description.get("render") or {}).get("max_depth", 64))
    work = os.path.join(args.out, "mitsuba-" + scene)
    os.makedirs(work, exist_ok=True)
    mscene = mi.load_dict(mr.convert(description, depth, 1, scene_dir=scene_dir, vol_dir=work, sampler=args.mitsuba_sampler))
    exact = np.array(mi.Bitmap(os.path.join(ROOT, "tests", "references", scene + ".exr")), dtype=np.float64)[..., :3]
    mi.render(mscene, seed=10**6, spp=1)  # the JIT compilation, not timed
    t0 = time.time()
    mi.render(mscene, seed=10**6 + 1, spp=4)
    rate = 4 / max(time.time() - t0, 1e-6)
    spp_pass = max(1, int(rate * seconds / 16))
    total, spent, spp, history, seed = None, 0.0, 0, [], 0
    # Passes until the next would end past `seconds`, nearer to it than to the last.
    while spent + 0.5 * spent / max(len(history), 1) < seconds:
        t0 = time.time()
        img = np.array(mi.render(mscene, seed=seed, spp=spp_pass), dtype=np.float64)[..., :3]
        spent += time.time() - t0
        seed += 1
        total = img * spp_pass if total is None else total + img * spp_pass
        spp += spp_pass
        history.append((spent, without_reference_noise(mr.metric(total / spp, exact), noise)))
    return {"scene": scene, "estimator": labelled("mitsuba", args.mitsuba_sampler), "seconds": spent, "iterations": spp, "error": history[-1][1],
            "exponent": fit_exponent(history, spent), "est_over_true": float("nan")}


def at_time(row, seconds):
    """The row's error brought to `seconds` along its fitted exponent."""
    k = row["exponent"] if math.isfinite(row["exponent"]) else 0.5
    return row["error"] * (row["seconds"] / seconds) ** k


def print_table(rows):
    print(f"\n{'scene':18} {'estimator':10} {'seconds':>8} {'its/spp':>8} {'error %':>8} {'mis/this':>8} "
          f"{'exponent':>8} {'est/true':>8}  shares")
    for scene in dict.fromkeys(r["scene"] for r in rows):
        group = [r for r in rows if r["scene"] == scene]
        for r in group:
            r["error"] = at_time(r, r["target_seconds"])
        mis = next((r["error"] for r in group if r["estimator"].startswith("spbpm-mis")), float("nan"))
        for r in group:
            ratio = mis / r["error"] if r["error"] > 0 else float("nan")
            shares = ""
            if r["estimator"].startswith("spbpm-mis"):
                shares = f"merged {r.get('merged_share') or float('nan'):.3f}; first {r.get('budget_first', '-')}, " \
                         f"last {r.get('budget_last', '-')}"
            print(f"{scene:18} {r['estimator']:10} {r['seconds']:8.1f} {r['iterations']:8d} {100 * r['error']:8.3f} "
                  f"{ratio:8.3f} {r['exponent']:8.3f} {r['est_over_true']:8.3f}  {shares}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--spbpm", default=os.path.join(ROOT, "build/renderer/spbpm"))
    p.add_argument("--out", default=os.path.join(ROOT, "build/bench-techniques"))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--surface-seconds", type=float, default=60)
    p.add_argument("--media-seconds", type=float, default=120)
    p.add_argument("--scenes", default=",".join(SCENES), help="comma-separated, of " + ", ".join(SCENES))
    p.add_argument("--estimators", default=",".join(ESTIMATORS + ["mitsuba"]))
    p.add_argument("--no-mitsuba", action="store_true")
    p.add_argument("--sampler", default="independent", choices=["independent", "stratified"],
                   help="spbpm's render.sampler (its rows are named ESTIMATOR-stratified for stratified)")
    p.add_argument("--mitsuba-sampler", default="independent",
                   help="Mitsuba's sampler: independent (its default), or stratified, multijitter, ...")
    p.add_argument("--fresh", action="store_true", help="render everything again, even what OUT holds")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    estimators = args.estimators.split(",")
    mitsuba = "mitsuba" in estimators and not args.no_mitsuba and mitsuba_available()
    rows = []
    for scene in args.scenes.split(","):
        if scene not in SCENES:
            sys.exit(f"techniques.py: --scenes: unknown scene '{scene}' (known: {', '.join(SCENES)})")
        seconds = args.surface_seconds if SCENES[scene] == "surface" else args.media_seconds
        with open(os.path.join(ROOT, "tests", "references", scene + ".json")) as f:
            noise = json.load(f)["estimated_error"]
        for estimator in estimators:
            if estimator == "mitsuba":
                row = render_mitsuba(args, scene, seconds, noise) if mitsuba else None
                if not row:
                    continue
                rows.append(row)
            elif estimator in ESTIMATORS:
                rows.append(render_spbpm(args, scene, estimator, seconds, noise))
            else:
                sys.exit(f"techniques.py: --estimators: unknown '{estimator}'")
            rows[-1]["target_seconds"] = seconds
            print(f"{scene} {estimator}: {100 * rows[-1]['error']:.3f} %", flush=True)
    print_table(rows)
    keys = ["scene", "estimator", "seconds", "iterations", "error", "exponent", "est_over_true", "merged_share",
            "budget_first", "budget_last"]
    with open(os.path.join(args.out, "techniques.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print(f"\nwrote {os.path.join(args.out, 'techniques.csv')}")


if __name__ == "__main__":
    main()
