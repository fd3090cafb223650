#!/usr/bin/env python3
"""Render an independent reference image of an spbpm scene with Mitsuba 3.

Reads one of our scene files (docs/scene-format.md), converts it to a
Mitsuba 3 scene dict, renders it in several independent passes (different
seeds), and writes

  OUT.exr   the mean of the passes: float32 linear RGB, ZIP compressed
  OUT.json  spp, seconds, passes, estimated_error (the spec's Accuracy metric
            of OUT.exr itself, estimated from the spread between the passes),
            Mitsuba version and variant

Mitsuba is only a tool for making references offline; the project never needs
it to build or test. Needs: pip install mitsuba pyyaml numpy. The llvm_ad_rgb
variant also needs libLLVM (apt-get install libllvm19; the script sets
DRJIT_LIBLLVM_PATH to /usr/lib/x86_64-linux-gnu/libLLVM-19.so if that exists).

Each finished pass is kept as .npy in --work-dir, so a run that is stopped can
be started again with the same arguments and goes on where it was; after each
pass OUT.exr and OUT.json are rewritten with what is done so far
("complete": false until all passes are done).

Example:
  nice -n 19 python3 bench/references/make_reference.py \
      scenes/cornell-box/scene.yaml -o tests/references/cornell-box.exr \
      --spp-per-pass 256 --passes 16 --threads 1
"""

import argparse
import datetime
import json
import math
import os
import struct
import sys
import tempfile
import time
import zlib

import numpy as np
import yaml

LLVM_DEFAULT = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"


class SceneError(Exception):
    pass


# --------------------------------------------------------------------------
# Scene file -> Mitsuba dict
# --------------------------------------------------------------------------

def colour(v, what):
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [float(v)] * 3
    if isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) for x in v):
        return [float(x) for x in v]
    raise SceneError(f"{what}: expected a number or [r, g, b], got {v!r}")


def vec3(v, what):
    if isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) for x in v):
        return [float(x) for x in v]
    raise SceneError(f"{what}: expected [x, y, z], got {v!r}")


def check_keys(d, allowed, what):
    if not isinstance(d, dict):
        raise SceneError(f"{what}: expected a mapping")
    extra = set(d) - set(allowed)
    if extra:
        raise SceneError(f"{what}: key(s) not supported by this converter: {sorted(extra)}")


def rotation_matrix(axis, angle_deg):
    """Right-handed rotation about axis (same as Mitsuba's Transform4f.rotate)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    t = math.radians(angle_deg)
    c, s = math.cos(t), math.sin(t)
    x, y, z = a
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    R = c * np.eye(3) + s * K + (1 - c) * np.outer(a, a)
    M = np.eye(4)
    M[:3, :3] = R
    return M


def transform_matrix(ops, what):
    """The spec's transform list, composed left to right: M = M1 * M2 * ... * Mn."""
    M = np.eye(4)
    if not isinstance(ops, list):
        raise SceneError(f"{what}: transform must be a list")
    for i, op in enumerate(ops):
        w = f"{what}.transform[{i}]"
        if not isinstance(op, dict) or len(op) != 1:
            raise SceneError(f"{w}: each operation is a mapping with one key")
        (k, v), = op.items()
        if k == "translate":
            T = np.eye(4)
            T[:3, 3] = vec3(v, w)
        elif k == "scale":
            s = [float(v)] * 3 if isinstance(v, (int, float)) else vec3(v, w)
            T = np.diag(s + [1.0])
        elif k == "rotate":
            check_keys(v, ["axis", "angle"], w)
            T = rotation_matrix(vec3(v["axis"], w), float(v["angle"]))
        elif k == "matrix":
            if not (isinstance(v, list) and len(v) == 16):
                raise SceneError(f"{w}: matrix needs 16 numbers, row-major")
            T = np.array(v, dtype=np.float64).reshape(4, 4)
        else:
            raise SceneError(f"{w}: unknown operation {k!r}")
        M = M @ T
    return M


def bsdf_dict(name, m):
    what = f"materials.{name}"
    t = m.get("type")
    if t == "diffuse":
        check_keys(m, ["type", "reflectance"], what)
        # Mitsuba's diffuse is one-sided (black from the back); our spec's
        # diffuse is two-sided Lambertian, hence the twosided wrapper.
        return {"type": "twosided",
                "bsdf": {"type": "diffuse",
                         "reflectance": {"type": "rgb",
                                         "value": colour(m.get("reflectance", 0.5), what)}}}
    if t == "dielectric":
        check_keys(m, ["type", "ior", "ext_ior"], what)
        # Smooth dielectric; is two-sided by nature in Mitsuba.
        return {"type": "dielectric",
                "int_ior": float(m.get("ior", 1.5046)),  # default as docs/scene-format.md (and Mitsuba)
                "ext_ior": float(m.get("ext_ior", 1.0))}
    if t == "conductor":
        check_keys(m, ["type", "reflectance"], what)
        # material 'none' = a perfect mirror (reflectance 1 at every angle),
        # scaled by specular_reflectance. Mitsuba's conductor is one-sided;
        # we take our mirror to reflect on both sides (matters only for open
        # shapes seen from the back, not for the closed spheres used here).
        return {"type": "twosided",
                "bsdf": {"type": "conductor", "material": "none",
                         "specular_reflectance": {"type": "rgb",
                                                  "value": colour(m.get("reflectance", 1.0), what)}}}
    if t is None or t == "null":
        check_keys(m, ["type"], what)
        return {"type": "null"}
    raise SceneError(f"{what}: material type {t!r} not supported by this converter")


def convert(scene, mitsuba_max_depth, spp_per_call):
    import mitsuba as mi

    check_keys(scene, ["camera", "film", "materials", "shapes", "lights", "render"], "scene")
    cam = scene["camera"]
    check_keys(cam, ["type", "fov", "fov_axis", "look_at"], "camera")
    if cam.get("type", "perspective") != "perspective":
        raise SceneError("camera: only perspective is supported")
    la = cam["look_at"]
    check_keys(la, ["origin", "target", "up"], "camera.look_at")
    film = scene["film"]
    check_keys(film, ["width", "height"], "film")

    d = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": mitsuba_max_depth, "hide_emitters": False},
        "sensor": {
            "type": "perspective",
            "fov": float(cam["fov"]),
            "fov_axis": cam.get("fov_axis", "x"),
            "to_world": mi.ScalarTransform4f().look_at(
                origin=vec3(la["origin"], "camera.look_at.origin"),
                target=vec3(la["target"], "camera.look_at.target"),
                up=vec3(la["up"], "camera.look_at.up")),
            "sampler": {"type": "independent", "sample_count": spp_per_call},
            "film": {
                "type": "hdrfilm",
                "width": int(film["width"]),
                "height": int(film["height"]),
                # The spec's pixel filter is a box: uniform samples in the
                # pixel, all weighing the same, none shared with neighbours.
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
                "component_format": "float32",
            },
        },
    }

    materials = scene.get("materials", {}) or {}
    for name, m in materials.items():
        d["mat-" + name] = bsdf_dict(name, m)

    for i, s in enumerate(scene.get("shapes", []) or []):
        what = f"shapes[{i}]"
        t = s.get("type")
        common = ["type", "material", "emission", "name"]
        if t in ("rectangle", "cube", "disk"):
            check_keys(s, common + ["transform"], what)
            sd = {"type": t}
            if "transform" in s:
                sd["to_world"] = mi.ScalarTransform4f(transform_matrix(s["transform"], what).tolist())
        elif t == "sphere":
            check_keys(s, common + ["center", "radius"], what)
            sd = {"type": "sphere", "center": vec3(s.get("center", [0, 0, 0]), what),
                  "radius": float(s.get("radius", 1.0))}
        elif t == "obj":
            check_keys(s, common + ["file", "transform"], what)
            sd = {"type": "obj", "filename": s["file"]}  # resolved relative to the scene folder
            if "transform" in s:
                sd["to_world"] = mi.ScalarTransform4f(transform_matrix(s["transform"], what).tolist())
        else:
            raise SceneError(f"{what}: shape type {t!r} not supported by this converter")
        mat = s.get("material")
        if mat is None:
            sd["bsdf"] = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.0] * 3}}
        else:
            if mat not in materials:
                raise SceneError(f"{what}: unknown material {mat!r}")
            sd["bsdf"] = {"type": "ref", "id": "mat-" + mat}
        if "emission" in s:
            # Mitsuba's area emitter emits from the front side only, as ours.
            sd["emitter"] = {"type": "area",
                             "radiance": {"type": "rgb", "value": colour(s["emission"], what + ".emission")}}
        d[f"shape-{i:03d}-{s.get('name', t)}"] = sd

    for i, l in enumerate(scene.get("lights", []) or []):
        what = f"lights[{i}]"
        t = l.get("type")
        if t == "point":
            check_keys(l, ["type", "position", "intensity"], what)
            ld = {"type": "point", "position": vec3(l["position"], what),
                  "intensity": {"type": "rgb", "value": colour(l["intensity"], what)}}
        elif t == "directional":
            check_keys(l, ["type", "direction", "irradiance"], what)
            ld = {"type": "directional", "direction": vec3(l["direction"], what),
                  "irradiance": {"type": "rgb", "value": colour(l["irradiance"], what)}}
        elif t == "constant":
            check_keys(l, ["type", "radiance"], what)
            ld = {"type": "constant", "radiance": {"type": "rgb", "value": colour(l["radiance"], what)}}
        else:
            raise SceneError(f"{what}: light type {t!r} not supported by this converter")
        d[f"light-{i:03d}"] = ld
    return d


# --------------------------------------------------------------------------
# The spec's Accuracy metric and the reference's own error
# --------------------------------------------------------------------------

def luminance(img):
    return 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]


def metric(render, exact):
    """Relative RMS error of luminance, exactly as the spec's Accuracy section."""
    Yh, Y = luminance(render).astype(np.float64), luminance(exact).astype(np.float64)
    eps = 0.01 * Y.mean()
    return float(np.sqrt(np.mean((Yh - Y) ** 2 / (Y ** 2 + eps ** 2))))


def estimate_error(passes):
    """Estimated metric(mean, exact) of the mean of K independent passes.

    'passes': per-pixel sample variance of luminance over the K passes, divided
    by K, against the mean's own luminance (needs K >= 2).
    'halves': metric-style spread of the means A, B of the two halves:
    Var(A - B) = 2 Var(A) and Var(mean) = Var(A) / 2, so error ~ spread / 2.
    """
    P = np.stack([luminance(p).astype(np.float64) for p in passes])
    K = P.shape[0]
    M = P.mean(axis=0)
    eps = 0.01 * M.mean()
    den = M ** 2 + eps ** 2
    out = {}
    if K >= 2:
        var_mean = P.var(axis=0, ddof=1) / K
        out["passes"] = float(np.sqrt(np.mean(var_mean / den)))
        h = K // 2
        A, B = P[:h].mean(axis=0), P[h:2 * h].mean(axis=0)
        # With K odd the last pass is left out of the halves; rescale to K.
        out["halves"] = float(np.sqrt(np.mean((A - B) ** 2 / den)) / 2 * math.sqrt(2 * h / K))
    return out


# --------------------------------------------------------------------------
# A minimal OpenEXR writer: scanline, ZIP compression, float32 R, G, B.
# (Mitsuba's own writer only offers PIZ or lossy DWAB.)
# --------------------------------------------------------------------------

def _attr(name, typ, data):
    return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(data)) + data


def write_exr_zip(path, img):
    img = np.ascontiguousarray(img, dtype=np.float32)
    h, w, c = img.shape
    assert c == 3
    chans = ["B", "G", "R"]  # channels are stored in alphabetical order
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n in chans) + b"\0"
    header = b"\x76\x2f\x31\x01" + struct.pack("<i", 2)
    header += _attr("channels", "chlist", chlist)
    header += _attr("compression", "compression", bytes([3]))  # ZIP_COMPRESSION
    header += _attr("dataWindow", "box2i", struct.pack("<iiii", 0, 0, w - 1, h - 1))
    header += _attr("displayWindow", "box2i", struct.pack("<iiii", 0, 0, w - 1, h - 1))
    header += _attr("lineOrder", "lineOrder", bytes([0]))
    header += _attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    header += _attr("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
    header += _attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
    header += b"\0"
    lines_per_block = 16
    nblocks = (h + lines_per_block - 1) // lines_per_block
    chunks = []
    order = [2, 1, 0]  # B, G, R from an RGB image
    for b in range(nblocks):
        y0 = b * lines_per_block
        rows = img[y0:y0 + lines_per_block]
        raw = b"".join(rows[r][:, ch].astype("<f4").tobytes() for r in range(rows.shape[0]) for ch in order)
        a = np.frombuffer(raw, dtype=np.uint8)
        t = np.concatenate([a[0::2], a[1::2]])                     # split even/odd bytes
        d = t.astype(np.int16)
        d[1:] = (t[1:].astype(np.int16) - t[:-1].astype(np.int16) + 128) & 0xFF  # predictor
        comp = zlib.compress(d.astype(np.uint8).tobytes(), 9)
        data = comp if len(comp) < len(raw) else raw
        chunks.append(struct.pack("<ii", y0, len(data)) + data)
    offsets, pos = [], len(header) + 8 * nblocks
    for ch in chunks:
        offsets.append(pos)
        pos += len(ch)
    blob = header + struct.pack(f"<{nblocks}Q", *offsets) + b"".join(chunks)
    atomic_write(path, blob)


def atomic_write(path, data):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".tmp-", suffix=os.path.basename(path))
    with os.fdopen(fd, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


# --------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", help="our scene YAML file")
    ap.add_argument("-o", "--output", required=True, help="output EXR (a JSON sidecar goes beside it)")
    ap.add_argument("--spp-per-pass", type=int, default=64)
    ap.add_argument("--passes", type=int, default=8, help="independent passes (>= 2 for an error estimate)")
    ap.add_argument("--spp-per-call", type=int, default=16,
                    help="samples per pixel in one mi.render call (bounds memory in the llvm variant)")
    ap.add_argument("--seed", type=int, default=None, help="base seed (default: the scene's render.seed, else 1)")
    ap.add_argument("--variant", default="llvm_ad_rgb", help="Mitsuba variant (falls back to scalar_rgb)")
    ap.add_argument("--threads", type=int, default=1, help="render threads (0 = every core)")
    ap.add_argument("--max-depth", type=int, default=None,
                    help="Mitsuba max_depth (default: the scene's render.max_depth, see below)")
    ap.add_argument("--work-dir", default=None,
                    help="where finished passes are kept (default: $TMPDIR/spbpm-make-reference/NAME)")
    ap.add_argument("--png", default=None, help="also write an sRGB preview PNG here")
    args = ap.parse_args()

    with open(args.scene) as f:
        scene = yaml.safe_load(f)
    render_cfg = scene.get("render", {}) or {}
    seed = args.seed if args.seed is not None else int(render_cfg.get("seed", 1))
    # Our max_depth counts path segments, exactly as Mitsuba's does ("1 = only
    # emitters seen directly, 2 = direct lighting"), so the value passes through.
    # (The references checked in were made with 65, one more bounce than that:
    # the walls' albedo^64 < 1e-9 makes the difference far smaller than the noise.)
    mdepth = args.max_depth if args.max_depth is not None else int(render_cfg.get("max_depth", 64))

    if not os.environ.get("DRJIT_LIBLLVM_PATH") and os.path.exists(LLVM_DEFAULT):
        os.environ["DRJIT_LIBLLVM_PATH"] = LLVM_DEFAULT
    import drjit as dr
    import mitsuba as mi
    variant = args.variant
    try:
        mi.set_variant(variant)
        if variant.startswith("llvm"):
            dr.zeros(mi.Float, 4).numpy()  # fails here if libLLVM is missing
    except Exception as e:  # noqa: BLE001
        print(f"variant {variant} unavailable ({e}); using scalar_rgb", file=sys.stderr)
        variant = "scalar_rgb"
        mi.set_variant(variant)
    if args.threads > 0:
        dr.set_thread_count(args.threads)
    mi.set_log_level(mi.LogLevel.Warn)

    if args.spp_per_pass % args.spp_per_call:
        sys.exit("--spp-per-pass must be a multiple of --spp-per-call")
    calls_per_pass = args.spp_per_pass // args.spp_per_call

    # Relative paths in our scene (obj files) are relative to its folder.
    scene_dir = os.path.dirname(os.path.abspath(args.scene))
    (mi.file_resolver() if hasattr(mi, "file_resolver") else mi.Thread.thread().file_resolver()).prepend(scene_dir)
    mscene = mi.load_dict(convert(scene, mdepth, args.spp_per_call))

    name = os.path.splitext(os.path.basename(args.output))[0]
    work = args.work_dir or os.path.join(tempfile.gettempdir(), "spbpm-make-reference", name)
    os.makedirs(work, exist_ok=True)
    json_path = os.path.splitext(args.output)[0] + ".json"
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)

    tag = f"s{seed}-d{mdepth}-spp{args.spp_per_pass}x{args.spp_per_call}-{variant}"
    passes, seconds = [], 0.0
    for k in range(args.passes):
        pfile = os.path.join(work, f"pass-{tag}-{k:03d}.npy")
        tfile = pfile[:-4] + ".seconds"
        if os.path.exists(pfile) and os.path.exists(tfile):
            passes.append(np.load(pfile))
            seconds += float(open(tfile).read())
            print(f"pass {k + 1}/{args.passes}: loaded from {pfile}", flush=True)
        else:
            t0 = time.time()
            acc = None
            for c in range(calls_per_pass):
                call_seed = seed * 100000 + k * calls_per_pass + c  # distinct per call
                img = np.array(mi.render(mscene, seed=call_seed, spp=args.spp_per_call), dtype=np.float64)
                acc = img if acc is None else acc + img
            img = (acc / calls_per_pass).astype(np.float32)
            dt = time.time() - t0
            np.save(pfile, img)
            with open(tfile, "w") as f:
                f.write(f"{dt}\n")
            passes.append(img)
            seconds += dt
            print(f"pass {k + 1}/{args.passes}: {dt:.1f} s", flush=True)

        mean = np.mean(np.stack(passes).astype(np.float64), axis=0).astype(np.float32)
        if not np.all(np.isfinite(mean)):
            sys.exit("non-finite pixels in the render")
        err = estimate_error(passes)
        write_exr_zip(args.output, mean)
        info = {
            "scene": os.path.relpath(os.path.abspath(args.scene)),
            "renderer": "mitsuba",
            "mitsuba_version": mi.__version__,
            "drjit_version": dr.__version__,
            "variant": variant,
            "integrator": "path",
            "mitsuba_max_depth": mdepth,
            "rfilter": "box",
            "width": int(mean.shape[1]),
            "height": int(mean.shape[0]),
            "seed": seed,
            "passes": len(passes),
            "passes_planned": args.passes,
            "spp_per_pass": args.spp_per_pass,
            "spp": args.spp_per_pass * len(passes),
            "seconds": round(seconds, 1),
            "threads": args.threads if args.threads > 0 else os.cpu_count(),
            "estimated_error": err.get("passes"),
            "estimated_error_halves": err.get("halves"),
            "estimated_error_note": "spec Accuracy metric of this image vs the exact one, "
                                    "from the spread of the independent passes",
            "complete": len(passes) == args.passes,
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        }
        atomic_write(json_path, json.dumps(info, indent=2) + "\n")
        if err:
            print(f"  after {len(passes)} passes ({info['spp']} spp, {seconds:.0f} s): "
                  f"estimated_error {err['passes']:.5f} (halves: {err['halves']:.5f})", flush=True)
        if args.png:
            bmp = mi.Bitmap(mean).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True)
            bmp.write(args.png)

    print(f"wrote {args.output} and {json_path}", flush=True)


if __name__ == "__main__":
    try:
        main()
    except SceneError as e:
        sys.exit(f"scene error: {e}")
