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

Participating media (the spec's media section, shapes' interior/exterior, the
camera's medium) become Mitsuba homogeneous / heterogeneous media rendered
with volpath (path without media). A vdb medium's grid is read with pyopenvdb
(Debian: apt-get install -y python3-openvdb; when this interpreter cannot
import it, /usr/bin/python3 reads the file, see --vdb-python) and written as
a Mitsuba .vol (dense over the active bounding box plus one voxel of zeros on
each side, inactive voxels 0) into the work folder, placed so that Mitsuba's
trilinear texture equals our index-space trilinear density everywhere.
  python3 make_reference.py --validate-media [--threads 1] [--spp 4096]
checks this numerically (homogeneous slabs against exp(-sigma_t d), the hg
phase function, Mitsuba's grid density against our trilinear one, and a
transmittance image through a VDB grid against the integral of our density).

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
import hashlib
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

LLVM_DEFAULT = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"
# Debian's python3-openvdb (pyopenvdb) is built for Debian's own python3 and
# numpy; when the running interpreter cannot import it, VDB files are read by
# this script run under that interpreter (see read_vdb_dense).
VDB_PYTHON_DEFAULT = "/usr/bin/python3"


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


# --------------------------------------------------------------------------
# Participating media (docs/scene-format.md, "Media")
# --------------------------------------------------------------------------

def phase_dict(p, what):
    """isotropic by default; {type: hg, g} is Mitsuba's hg (g > 0 scatters forward in both)."""
    if p is None:
        return {"type": "isotropic"}
    check_keys(p, ["type", "g"], what)
    t = p.get("type", "isotropic")
    if t == "isotropic":
        check_keys(p, ["type"], what)
        return {"type": "isotropic"}
    if t == "hg":
        g = float(p.get("g", 0.0))
        if not -1 < g < 1:
            raise SceneError(f"{what}.g: must lie in (-1, 1), got {g}")
        return {"type": "hg", "g": g}
    raise SceneError(f"{what}: phase function type {t!r} not supported (isotropic, hg)")


def homogeneous_coefficients(m, what):
    """(sigma_t, albedo) per RGB channel of a homogeneous medium, scale applied.

    Either sigma_t (default 1) and albedo (default 1), or sigma_a and sigma_s
    (default 0): sigma_t = sigma_a + sigma_s, albedo = sigma_s / sigma_t per
    channel (0 where sigma_t = 0); none of the four is an error, as in the
    spec. scale (default 1) multiplies the extinction.
    """
    if not any(k in m for k in ("sigma_t", "albedo", "sigma_a", "sigma_s")):
        raise SceneError(f"{what}: give sigma_t (and albedo) or sigma_a and sigma_s")
    if "sigma_t" in m or "albedo" in m:
        if "sigma_a" in m or "sigma_s" in m:
            raise SceneError(f"{what}: give either sigma_t and albedo, or sigma_a and sigma_s")
        st = np.array(colour(m.get("sigma_t", 1.0), what + ".sigma_t"))
        albedo = np.array(colour(m.get("albedo", 1.0), what + ".albedo"))
    else:
        sa = np.array(colour(m.get("sigma_a", 0.0), what + ".sigma_a"))
        ss = np.array(colour(m.get("sigma_s", 0.0), what + ".sigma_s"))
        st = sa + ss
        albedo = np.divide(ss, st, out=np.zeros(3), where=st > 0)
    scale = float(m.get("scale", 1.0))
    if np.any(st < 0) or np.any(albedo < 0) or np.any(albedo > 1) or scale < 0:
        raise SceneError(f"{what}: sigma_t, sigma_a, sigma_s, scale must be >= 0 and albedo in [0, 1]")
    return (st * scale).tolist(), albedo.tolist()


def _is_linear(t):
    v = t.isLinear
    return v() if callable(v) else bool(v)


def read_vdb_dense_here(path, grid_name):
    """Reads a float grid with pyopenvdb (must be importable here).

    Returns (dense, lower, index_to_world, active_voxels, background):
      dense   float32 array indexed [i, j, k] (x first) over the active
              bounding box padded by one voxel of zeros on each side; every
              inactive voxel is 0 (our density is zero outside active voxels)
      lower   the index coordinate of dense[0, 0, 0] (active minimum - 1)
      index_to_world  the grid's affine transform as a 4x4 matrix acting on
              column vectors [i, j, k, 1]
    """
    import pyopenvdb as vdb
    try:
        grid = vdb.read(path, grid_name)
    except Exception as e:  # noqa: BLE001
        raise SceneError(f"{path}: cannot read grid {grid_name!r}: {e}")
    if not isinstance(grid, vdb.FloatGrid):
        raise SceneError(f"{path}: grid {grid_name!r} is a {type(grid).__name__}, not a float grid")
    t = grid.transform
    if not _is_linear(t):
        raise SceneError(f"{path}: grid {grid_name!r} has a non-affine (frustum) transform")
    o = np.array(t.indexToWorld((0.0, 0.0, 0.0)))
    M = np.eye(4)
    for a in range(3):
        e = [0.0, 0.0, 0.0]
        e[a] = 1.0
        M[:3, a] = np.array(t.indexToWorld(tuple(e))) - o
    M[:3, 3] = o
    n_active = int(grid.activeVoxelCount())
    if n_active == 0:
        return np.zeros((1, 1, 1), np.float32), [0, 0, 0], M, 0
    lo, hi = grid.evalActiveVoxelBoundingBox()
    g = grid.deepCopy()
    g.mapOff(lambda v: 0.0)      # inactive voxels and tiles count as 0
    g.background = 0.0
    dims = [hi[a] - lo[a] + 1 for a in range(3)]
    inner = np.zeros(dims, dtype=np.float32)
    g.copyToArray(inner, ijk=tuple(int(x) for x in lo))
    if not np.all(np.isfinite(inner)) or np.any(inner < 0):
        raise SceneError(f"{path}: grid {grid_name!r} has a negative, NaN or infinite voxel")
    dense = np.zeros([d + 2 for d in dims], dtype=np.float32)
    dense[1:-1, 1:-1, 1:-1] = inner
    return dense, [int(lo[a]) - 1 for a in range(3)], M, n_active


def read_vdb_dense(path, grid_name, vdb_python=None):
    """read_vdb_dense_here, in this interpreter if it has pyopenvdb, else in
    vdb_python (Debian's /usr/bin/python3 with python3-openvdb) via --vdb-dump."""
    try:
        import pyopenvdb  # noqa: F401
        return read_vdb_dense_here(path, grid_name)
    except ImportError:
        pass
    py = vdb_python or VDB_PYTHON_DEFAULT
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "grid.npz")
        r = subprocess.run([py, os.path.abspath(__file__), "--vdb-dump", path, grid_name, out],
                           capture_output=True, text=True)
        if r.returncode != 0:
            msg = (r.stderr or r.stdout).strip().splitlines()
            raise SceneError(f"{path}: reading the VDB with {py} failed: {msg[-1] if msg else r.returncode} "
                             "(needs pyopenvdb: apt-get install -y python3-openvdb)")
        z = np.load(out)
        return z["dense"], [int(x) for x in z["lower"]], z["index_to_world"], int(z["active"])


def vdb_dump_main(argv):
    """--vdb-dump IN.vdb GRID OUT.npz: the part that needs pyopenvdb."""
    path, grid_name, out = argv
    try:
        dense, lower, M, n = read_vdb_dense_here(path, grid_name)
    except SceneError as e:
        sys.exit(str(e))
    np.savez(out, dense=dense, lower=np.array(lower), index_to_world=M, active=np.array(n))


def write_vol(path, data, bbox):
    """Mitsuba's gridvolume .vol: 'VOL', version 3, encoding 1 (float32),
    xres, yres, zres, channels (int32), bbox (6 float32), then the data with
    x fastest: data[((z * yres + y) * xres + x) * channels + c].
    'data' is indexed [x, y, z] or [x, y, z, c]."""
    if data.ndim == 3:
        data = data[..., None]
    xres, yres, zres, ch = data.shape
    header = b"VOL" + struct.pack("<B", 3) + struct.pack("<iiiii", 1, xres, yres, zres, ch)
    header += struct.pack("<6f", *[float(v) for v in bbox])
    body = np.ascontiguousarray(np.transpose(data, (2, 1, 0, 3)), dtype="<f4").tobytes()
    atomic_write(path, header + body)


def grid_to_world(index_to_world, lower, res, user_transform=None):
    """Mitsuba's gridvolume to_world for a dense grid whose voxel [0,0,0] sits
    at index coordinate 'lower'.

    Mitsuba's texture (dr::Texture3f, trilinear, clamp) has texel i's centre at
    local u = (i + 0.5) / res; ours has voxel (lower + i) at index lower + i.
    So index = lower - 0.5 + res * u, and
    to_world = user_transform * index_to_world * translate(lower - 0.5) * scale(res).
    Outside the unit cube 'clamp' repeats the edge texels, the zero padding.
    """
    T = np.eye(4)
    T[:3, 3] = np.asarray(lower, dtype=np.float64) - 0.5
    S = np.diag([float(r) for r in res] + [1.0])
    U = np.eye(4) if user_transform is None else user_transform
    return U @ np.asarray(index_to_world) @ T @ S


def unit_cube_bbox(M):
    c = np.array([[x, y, z, 1.0] for x in (0, 1) for y in (0, 1) for z in (0, 1)])
    w = (M @ c.T).T[:, :3]
    return list(w.min(axis=0)) + list(w.max(axis=0))


def vdb_medium_dict(name, m, scene_dir, vol_dir, vdb_python=None, info=None):
    what = f"media.{name}"
    check_keys(m, ["type", "file", "grid", "scale", "albedo", "sigma_t", "transform", "phase"], what)
    if "file" not in m:
        raise SceneError(f"{what}: file is required")
    path = m["file"] if os.path.isabs(m["file"]) else os.path.join(scene_dir, m["file"])
    grid_name = m.get("grid", "density")
    scale = float(m.get("scale", 1.0))
    st = np.array(colour(m.get("sigma_t", 1.0), what + ".sigma_t")) * scale
    albedo = colour(m.get("albedo", 1.0), what + ".albedo")
    user_T = transform_matrix(m["transform"], what) if "transform" in m else None
    if user_T is not None and abs(np.linalg.det(user_T[:3, :3])) == 0:
        raise SceneError(f"{what}.transform: is singular")
    dense, lower, i2w, n_active = read_vdb_dense(path, grid_name, vdb_python)
    res = list(dense.shape)
    to_world = grid_to_world(i2w, lower, res, user_T)
    if st[0] == st[1] == st[2]:
        # Grey extinction: Mitsuba's heterogeneous 'scale' (a float) carries it.
        data, mscale = dense, float(st[0])
    else:
        # Coloured extinction: a 3-channel grid of density * sigma_t.
        data, mscale = dense[..., None] * st.astype(np.float32), 1.0
    os.makedirs(vol_dir, exist_ok=True)
    vol = os.path.join(vol_dir, f"medium-{name}.vol")
    write_vol(vol, data, unit_cube_bbox(to_world))
    if info is not None:
        info[name] = {"type": "vdb", "file": os.path.relpath(path), "grid": grid_name,
                      "sigma_t": st.tolist(), "albedo": albedo,
                      "phase": phase_dict(m.get("phase"), what + ".phase"), "active_voxels": n_active,
                      "dense_resolution": res, "lower_padded_index": lower,
                      "max_density": float(dense.max()), "vol": vol,
                      "index_to_world": np.asarray(i2w).tolist(),
                      "to_world": to_world.tolist(), "mitsuba_scale": mscale}
    import mitsuba as mi
    return {"type": "heterogeneous",
            "sigma_t": {"type": "gridvolume", "filename": vol, "filter_type": "trilinear",
                        "wrap_mode": "clamp", "raw": True,
                        "to_world": mi.ScalarTransform4f(to_world.tolist())},
            "scale": mscale,
            "albedo": {"type": "constvolume", "value": {"type": "rgb", "value": albedo}},
            "phase": phase_dict(m.get("phase"), what + ".phase")}


def medium_dict(name, m, scene_dir, vol_dir, vdb_python=None, info=None):
    what = f"media.{name}"
    if not isinstance(m, dict):
        raise SceneError(f"{what}: expected a mapping")
    t = m.get("type")
    if t == "homogeneous":
        check_keys(m, ["type", "sigma_t", "albedo", "sigma_a", "sigma_s", "scale", "phase"], what)
        st, albedo = homogeneous_coefficients(m, what)
        if info is not None:
            info[name] = {"type": "homogeneous", "sigma_t": st, "albedo": albedo,
                          "phase": phase_dict(m.get("phase"), what + ".phase")}
        return {"type": "homogeneous",
                # 'rgb' refuses values above 1 (a reflectance); sigma_t is not bounded.
                "sigma_t": {"type": "srgb", "color": st, "unbounded": True},
                "albedo": {"type": "rgb", "value": albedo},
                "scale": 1.0,
                "phase": phase_dict(m.get("phase"), what + ".phase")}
    if t == "vdb":
        return vdb_medium_dict(name, m, scene_dir, vol_dir, vdb_python, info)
    raise SceneError(f"{what}: medium type {t!r} not supported (homogeneous, vdb)")


def medium_ref(media, name, what):
    if name not in media:
        raise SceneError(f"{what}: unknown medium {name!r}")
    return {"type": "ref", "id": "medium-" + name}


def has_media(scene):
    return bool(scene.get("media"))


def convert(scene, mitsuba_max_depth, spp_per_call, scene_dir=".", vol_dir=None, vdb_python=None,
            media_info=None, rr_depth=None, sampler="independent"):
    """Our scene -> a Mitsuba scene dict. With media, the integrator is volpath
    (path otherwise) with the same max_depth; VDB grids are written as .vol
    files into vol_dir; media_info (a dict) receives what was converted."""
    import mitsuba as mi

    check_keys(scene, ["camera", "film", "materials", "shapes", "lights", "media", "render"], "scene")
    cam = scene["camera"]
    check_keys(cam, ["type", "fov", "fov_axis", "look_at", "transform", "medium"], "camera")
    if cam.get("type", "perspective") != "perspective":
        raise SceneError("camera: only perspective is supported")
    if ("look_at" in cam) == ("transform" in cam):
        raise SceneError("camera: give look_at or transform (not both)")
    if "look_at" in cam:
        la = cam["look_at"]
        check_keys(la, ["origin", "target", "up"], "camera.look_at")
        cam_to_world = mi.ScalarTransform4f().look_at(
            origin=vec3(la["origin"], "camera.look_at.origin"),
            target=vec3(la["target"], "camera.look_at.target"),
            up=vec3(la.get("up", [0, 1, 0]), "camera.look_at.up"))
    else:
        # The spec's camera transform uses Mitsuba's sensor frame as it is.
        cam_to_world = mi.ScalarTransform4f(transform_matrix(cam["transform"], "camera").tolist())
    film = scene.get("film", {}) or {}
    check_keys(film, ["width", "height"], "film")

    media = scene.get("media", {}) or {}
    if not isinstance(media, dict):
        raise SceneError("media: expected a mapping of names to media")
    integrator = "volpath" if media else "path"
    d = {
        "type": "scene",
        # volpath whenever there are media: it handles null boundaries, medium
        # transitions and free-flight sampling; null surfaces do not count as
        # a bounce there, as in our spec.
        "integrator": {"type": integrator, "max_depth": mitsuba_max_depth, "hide_emitters": False},
        "sensor": {
            "type": "perspective",
            "fov": float(cam.get("fov", 39.3077)),
            "fov_axis": cam.get("fov_axis", "x"),
            "to_world": cam_to_world,
            "sampler": {"type": sampler, "sample_count": spp_per_call},
            "film": {
                "type": "hdrfilm",
                "width": int(film.get("width", 256)),
                "height": int(film.get("height", 256)),
                # The spec's pixel filter is a box: uniform samples in the
                # pixel, all weighing the same, none shared with neighbours.
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
                "component_format": "float32",
            },
        },
    }

    for name, m in media.items():
        d["medium-" + name] = medium_dict(name, m, scene_dir, vol_dir or tempfile.gettempdir(), vdb_python,
                                          media_info)
    if rr_depth is not None:
        d["integrator"]["rr_depth"] = int(rr_depth)
    if cam.get("medium") is not None:
        d["sensor"]["medium"] = medium_ref(media, cam["medium"], "camera.medium")

    materials = scene.get("materials", {}) or {}
    for name, m in materials.items():
        d["mat-" + name] = bsdf_dict(name, m)

    for i, s in enumerate(scene.get("shapes", []) or []):
        what = f"shapes[{i}]"
        t = s.get("type")
        common = ["type", "material", "emission", "name", "interior", "exterior"]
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
            # The spec's default material: two-sided diffuse, reflectance 0.5.
            sd["bsdf"] = bsdf_dict("(default)", {"type": "diffuse", "reflectance": 0.5})
        else:
            if mat not in materials:
                raise SceneError(f"{what}: unknown material {mat!r}")
            sd["bsdf"] = {"type": "ref", "id": "mat-" + mat}
        # Medium boundaries: Mitsuba's interior (back side) / exterior (front
        # side) media, our spec's convention. A ray crossing a shape that names
        # neither stays in its medium, in both renderers.
        for side in ("interior", "exterior"):
            if s.get(side) is not None:
                sd[side] = medium_ref(media, s[side], f"{what}.{side}")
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
        elif t == "spot":
            check_keys(l, ["type", "position", "target", "intensity", "cutoff_angle", "beam_width"], what)
            pos, tgt = np.array(vec3(l["position"], what)), np.array(vec3(l["target"], what))
            axis = tgt - pos
            if not np.linalg.norm(axis) > 0:
                raise SceneError(f"{what}: position and target must differ")
            # The spot is symmetric about its axis: any up not along it will do.
            up = [0.0, 1.0, 0.0] if abs(axis[1]) < 0.9 * np.linalg.norm(axis) else [1.0, 0.0, 0.0]
            cutoff = float(l.get("cutoff_angle", 20.0))
            ld = {"type": "spot", "to_world": mi.ScalarTransform4f().look_at(origin=pos.tolist(),
                                                                             target=tgt.tolist(), up=up),
                  "intensity": {"type": "rgb", "value": colour(l.get("intensity", 1.0), what)},
                  "cutoff_angle": cutoff, "beam_width": float(l.get("beam_width", 0.75 * cutoff))}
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
# --validate-media: numerical checks of the media conversion
# --------------------------------------------------------------------------

# The test grid of --validate-media (index coordinates): a linear ramp over an
# active box, one isolated active voxel, and two INACTIVE voxels holding
# non-zero values that must read as 0.
_TEST_RAMP_LO, _TEST_RAMP_HI = (3, -4, 0), (9, 2, 5)
_TEST_SINGLE = ((14, 0, 2), 4.0)
_TEST_INACTIVE = (((12, 0, 2), 9.0), ((6, 6, 3), 9.0))


def _test_ramp(i, j, k):
    return 1.0 + 0.5 * i + 0.25 * j - 0.125 * k


def _test_index_to_world():
    """An affine index-to-world map with rotation, anisotropic voxels and a shift."""
    S = np.diag([0.05, 0.06, 0.07, 1.0])
    R = rotation_matrix([1.0, 2.0, 3.0], 30.0)
    T = np.eye(4)
    T[:3, 3] = [0.1, -0.2, 0.3]
    return T @ R @ S


def _test_active_values():
    vals = {}
    lo, hi = _TEST_RAMP_LO, _TEST_RAMP_HI
    for i in range(lo[0], hi[0] + 1):
        for j in range(lo[1], hi[1] + 1):
            for k in range(lo[2], hi[2] + 1):
                vals[(i, j, k)] = _test_ramp(i, j, k)
    vals[_TEST_SINGLE[0]] = _TEST_SINGLE[1]
    return vals


def vdb_make_test_main(argv):
    """--vdb-make-test OUT.vdb (under a python3 with pyopenvdb)."""
    import pyopenvdb as vdb
    g = vdb.FloatGrid(background=0.0)
    g.name = "density"
    # pyopenvdb's matrix is OpenVDB's row-vector convention: the transpose.
    g.transform = vdb.createLinearTransform(_test_index_to_world().T.tolist())
    acc = g.getAccessor()
    for ijk, v in _test_active_values().items():
        acc.setValueOn(ijk, v)
    for ijk, v in _TEST_INACTIVE:
        acc.setValueOff(ijk, v)
    vdb.write(argv[0], grids=[g])


class VoxelLookup:
    """Voxel values by integer index from a {(i, j, k): value} dict of ACTIVE
    voxels; every other voxel is 0. (A plain table over the dict's bounds,
    made here independently of the converter's dense grid.)"""

    def __init__(self, vals):
        keys = np.array(list(vals.keys()))
        self.lo = keys.min(axis=0)
        self.table = np.zeros(keys.max(axis=0) - self.lo + 1)
        for k, v in vals.items():
            self.table[tuple(np.array(k) - self.lo)] = v

    def __call__(self, ijk):
        q = ijk - self.lo
        inside = np.all((q >= 0) & (q < self.table.shape), axis=1)
        out = np.zeros(len(q))
        qi = q[inside]
        out[inside] = self.table[qi[:, 0], qi[:, 1], qi[:, 2]]
        return out


def trilinear_reference(p_index, lookup):
    """Our density: trilinear in index space, voxel centres at integer
    coordinates, 0 at every voxel that is not active. p_index: (N, 3)."""
    f = np.floor(p_index)
    w = p_index - f
    f = f.astype(np.int64)
    out = np.zeros(len(p_index))
    for dx in (0, 1):
        for dy in (0, 1):
            for dz in (0, 1):
                wt = ((w[:, 0] if dx else 1 - w[:, 0]) * (w[:, 1] if dy else 1 - w[:, 1])
                      * (w[:, 2] if dz else 1 - w[:, 2]))
                out += wt * lookup(f + np.array([dx, dy, dz]))
    return out


def _ortho_transmittance_scene(mi, medium, bounds_to_world, cam_to_world, res, spp):
    return {
        "type": "scene",
        "integrator": {"type": "volpath", "max_depth": 64, "hide_emitters": False},
        "sensor": {"type": "orthographic", "to_world": cam_to_world,
                   "sampler": {"type": "independent", "sample_count": spp},
                   "film": {"type": "hdrfilm", "width": res, "height": res, "rfilter": {"type": "box"},
                            "pixel_format": "rgb", "component_format": "float32"}},
        "medium-test": medium,
        "bounds": {"type": "cube", "to_world": bounds_to_world, "bsdf": {"type": "null"},
                   "interior": {"type": "ref", "id": "medium-test"}},
        "env": {"type": "constant", "radiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}},
    }


def _render_mean(mi, scene_dict, spp, calls, seed0):
    sc = mi.load_dict(scene_dict)
    acc = 0.0
    for c in range(calls):
        acc = acc + np.array(mi.render(sc, seed=seed0 + c, spp=spp), dtype=np.float64)
    return acc / calls, sc


def validate_media_main(argv):
    ap = argparse.ArgumentParser(prog="make_reference.py --validate-media",
                                 description="Checks the media conversion numerically against Mitsuba 3.")
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--spp", type=int, default=4096, help="samples per pixel of each transmittance image")
    ap.add_argument("--vdb-python", default=None)
    ap.add_argument("--json", default=None, help="also write the figures here")
    args = ap.parse_args(argv)
    if not os.environ.get("DRJIT_LIBLLVM_PATH") and os.path.exists(LLVM_DEFAULT):
        os.environ["DRJIT_LIBLLVM_PATH"] = LLVM_DEFAULT
    import drjit as dr
    import mitsuba as mi
    mi.set_variant(args.variant)
    if args.threads > 0:
        dr.set_thread_count(args.threads)
    mi.set_log_level(mi.LogLevel.Warn)
    report, ok = {}, True
    calls, spp_call = max(1, args.spp // 256), min(args.spp, 256)

    def check(name, cond, figures):
        nonlocal ok
        ok &= bool(cond)
        report[name] = dict(figures, passed=bool(cond))
        print(f"[{'ok' if cond else 'FAIL'}] {name}: " + ", ".join(
            f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in figures.items()), flush=True)

    # 1. Coefficient conversion.
    st, al = homogeneous_coefficients({"sigma_a": [0.1, 0.2, 0.0], "sigma_s": [0.3, 0.0, 0.0], "scale": 2}, "t")
    check("sigma_a+sigma_s -> sigma_t, albedo",
          np.allclose(st, [0.8, 0.4, 0.0]) and np.allclose(al, [0.75, 0.0, 0.0]),
          {"sigma_t": str(st), "albedo": str(al)})

    # 2. Phase function: Mitsuba's hg with g > 0 peaks forward (wo = ray direction).
    g = 0.6
    ph = mi.load_dict({"type": "hg", "g": g})
    mei = dr.zeros(mi.MediumInteraction3f)
    mei.wi = mi.Vector3f(0, 0, -1)           # the ray travels along +z
    mei.sh_frame = mi.Frame3f(mei.wi)
    ctx = mi.PhaseFunctionContext(None)
    res_ph = ph.eval_pdf(ctx, mei, mi.Vector3f(0, 0, 1)) if hasattr(ph, "eval_pdf") else None
    fwd = float(np.array(res_ph[0] if isinstance(res_ph, tuple) else ph.eval(ctx, mei, mi.Vector3f(0, 0, 1))).ravel()[0])
    res_b = ph.eval_pdf(ctx, mei, mi.Vector3f(0, 0, -1)) if hasattr(ph, "eval_pdf") else None
    bwd = float(np.array(res_b[0] if isinstance(res_b, tuple) else ph.eval(ctx, mei, mi.Vector3f(0, 0, -1))).ravel()[0])
    hg = lambda c: (1 - g * g) / (4 * math.pi * (1 + g * g - 2 * g * c) ** 1.5)  # noqa: E731
    check("hg g=0.6 forward/backward", abs(fwd / hg(1) - 1) < 1e-4 and abs(bwd / hg(-1) - 1) < 1e-4,
          {"mitsuba_forward": fwd, "ours_forward": hg(1), "mitsuba_backward": bwd, "ours_backward": hg(-1)})

    # 3. Homogeneous slab of thickness d seen through by an orthographic camera,
    #    backlit by a uniform environment of radiance 1.
    d = 1.3
    slab = mi.ScalarTransform4f().scale([10.0, 10.0, d / 2])
    cam = mi.ScalarTransform4f().look_at(origin=[0, 0, 5], target=[0, 0, 0], up=[0, 1, 0]) @ \
        mi.ScalarTransform4f().scale([0.5, 0.5, 1])
    cases = [
        ("homogeneous sigma_t [0.5,1,2], albedo 0", {"type": "homogeneous", "sigma_t": [0.5, 1.0, 2.0], "albedo": 0}),
        ("homogeneous sigma_a 0.3, scale 2", {"type": "homogeneous", "sigma_a": 0.3, "sigma_s": 0.0, "scale": 2}),
    ]
    for label, m in cases:
        md = medium_dict("test", m, ".", tempfile.gettempdir())
        img, _ = _render_mean(mi, _ortho_transmittance_scene(mi, md, slab, cam, 16, spp_call), spp_call, calls, 17)
        st_eff, _ = homogeneous_coefficients(m, "t")
        want = np.exp(-np.array(st_eff) * d)
        got = img.reshape(-1, 3).mean(axis=0)
        n = img.shape[0] * img.shape[1] * spp_call * calls
        sd = np.sqrt(want * (1 - want) / n)      # binary estimator: each path escapes or is absorbed
        z = np.abs(got - want) / np.maximum(sd, 1e-12)
        check(label, bool(np.all(z < 4)), {"exp(-sigma_t d)": str(np.round(want, 5)),
                                            "mitsuba": str(np.round(got, 5)), "max_z": float(z.max())})
    # Albedo 1 in a uniform environment of radiance 1: the radiance is 1 everywhere.
    md = medium_dict("test", {"type": "homogeneous", "sigma_t": 1.5, "albedo": 1.0,
                              "phase": {"type": "hg", "g": 0.6}}, ".", tempfile.gettempdir())
    img, _ = _render_mean(mi, _ortho_transmittance_scene(mi, md, slab, cam, 16, spp_call), spp_call, calls, 31)
    px = img.reshape(-1, 3)
    got = px.mean(axis=0)
    z = np.abs(got - 1) / np.maximum(px.std(axis=0, ddof=1) / math.sqrt(len(px)), 1e-12)  # pixels are independent
    check("homogeneous albedo 1, hg 0.6, uniform light (exact: 1)", bool(np.all(z < 4)),
          {"mitsuba": str(np.round(got, 5)), "max_z": float(z.max())})

    # 4. VDB: write the test grid with pyopenvdb, convert it, compare Mitsuba's
    #    interpolated density with our trilinear one at many points.
    tmp = tempfile.mkdtemp(prefix="spbpm-validate-media-")
    vdb_path = os.path.join(tmp, "test.vdb")
    py = args.vdb_python or (sys.executable if _has_pyopenvdb() else VDB_PYTHON_DEFAULT)
    r = subprocess.run([py, os.path.abspath(__file__), "--vdb-make-test", vdb_path], capture_output=True, text=True)
    if r.returncode:
        sys.exit(f"cannot write the test VDB with {py}: {r.stderr.strip()}")
    user_ops = [{"translate": [0.2, 0.0, -0.1]}, {"rotate": {"axis": [0, 0, 1], "angle": 15}}, {"scale": 1.3}]
    scale, sigma_t = 3.0, 2.0
    m = {"type": "vdb", "file": vdb_path, "scale": scale, "sigma_t": sigma_t, "albedo": 0.0, "transform": user_ops}
    info = {}
    md = medium_dict("test", m, ".", tmp, args.vdb_python, info)
    inf = info["test"]
    U = transform_matrix(user_ops, "t")
    W = U @ _test_index_to_world()                    # our index -> world
    Winv = np.linalg.inv(W)
    vals = _test_active_values()
    lookup = VoxelLookup(vals)
    check("VDB read: lower padded index, resolution, index-to-world",
          inf["lower_padded_index"] == [2, -5, -1] and inf["dense_resolution"] == [14, 9, 8]
          and inf["active_voxels"] == len(vals)
          and np.allclose(inf["index_to_world"], _test_index_to_world(), atol=1e-12),
          {"lower": str(inf["lower_padded_index"]), "res": str(inf["dense_resolution"]),
           "active": inf["active_voxels"],
           "index_to_world_max_err": float(np.abs(np.array(inf["index_to_world"]) - _test_index_to_world()).max())})
    rng = np.random.default_rng(5)
    # Random points over the padded index box and 3 voxels beyond it, voxel
    # centres, half-way points, and points around the isolated voxel.
    pts = [rng.uniform([-1, -8, -4], [18, 6, 9], size=(20000, 3))]
    grid_pts = np.stack(np.meshgrid(np.arange(1, 17), np.arange(-6, 5), np.arange(-2, 8), indexing="ij"), -1)
    pts += [grid_pts.reshape(-1, 3).astype(float), grid_pts.reshape(-1, 3) + 0.5,
            np.array(_TEST_SINGLE[0]) + rng.uniform(-1.2, 1.2, size=(2000, 3))]
    p_idx = np.concatenate(pts)
    p_world = (W @ np.c_[p_idx, np.ones(len(p_idx))].T).T[:, :3]
    want = trilinear_reference(p_idx, lookup)
    vol = mi.load_dict(md["sigma_t"])
    it = dr.zeros(mi.Interaction3f, len(p_world))
    it.p = mi.Point3f(*[mi.Float(np.ascontiguousarray(p_world[:, a], dtype=np.float32)) for a in range(3)])
    got = np.array(vol.eval_1(it)) * md["scale"]
    want_sigma = want * scale * sigma_t
    err = np.abs(got - want_sigma)
    check("VDB density: Mitsuba sigma_t(x) vs scale*sigma_t*trilinear (N points)",
          float(err.max()) < 1e-3 * float(want_sigma.max()),
          {"N": len(p_idx), "max_sigma_t": float(want_sigma.max()), "max_abs_err": float(err.max()),
           "rms_err": float(np.sqrt(np.mean(err ** 2))),
           "max_abs_err_where_ours_0": float(err[want == 0].max()),
           "nonzero_where_ours_0": int(np.sum(got[want == 0] > 1e-6))})
    # Sanity of the check itself: the same comparison with the texel centres
    # off by half a voxel must fail clearly.
    shifted = trilinear_reference(p_idx + 0.5, lookup) * scale * sigma_t
    report["VDB density: control (half-voxel shift)"] = {"max_abs_err": float(np.abs(got - shifted).max())}
    print(f"  control: the same points against a half-voxel shift differ by up to "
          f"{np.abs(got - shifted).max():.3g}", flush=True)
    # A coloured sigma_t becomes a 3-channel grid of density * sigma_t.
    st_rgb = [1.0, 2.0, 0.5]
    md3 = medium_dict("test3", dict(m, sigma_t=st_rgb), ".", tmp, args.vdb_python)
    vol3 = mi.load_dict(md3["sigma_t"])
    got3 = np.stack([np.array(c) for c in vol3.eval(it)], -1) * md3["scale"]
    want3 = want[:, None] * scale * np.array(st_rgb)[None, :]
    err3 = np.abs(got3 - want3)
    check("VDB density, sigma_t [1, 2, 0.5] (3-channel grid)", float(err3.max()) < 1e-3 * float(want3.max()),
          {"max_sigma_t": float(want3.max()), "max_abs_err": float(err3.max())})

    # 5. VDB end-to-end: transmittance image through the grid (albedo 0,
    #    uniform light 1) against exp(-integral) of our density along the
    #    camera's own rays, averaged over each pixel.
    corners = np.array([[x, y, z, 1.0] for x in (-1, 16) for y in (-6, 4) for z in (-2, 7)])
    wc = (W @ corners.T).T[:, :3]
    centre = wc.mean(axis=0)
    half = (wc.max(axis=0) - wc.min(axis=0)).max() / 2 * 1.05
    bounds = mi.ScalarTransform4f().translate(centre.tolist()) @ mi.ScalarTransform4f().scale([float(half)] * 3)
    view = np.array([0.3, 0.5, 1.0]) / np.linalg.norm([0.3, 0.5, 1.0])
    eye = centre + 4 * half * view
    res_img = 12
    cam_vdb = mi.ScalarTransform4f().look_at(origin=eye.tolist(), target=centre.tolist(), up=[0, 1, 0]) @ \
        mi.ScalarTransform4f().scale([half * 0.6, half * 0.6, 1])
    sd_ = _ortho_transmittance_scene(mi, md, bounds, cam_vdb, res_img, spp_call)
    img, sc = _render_mean(mi, sd_, spp_call, calls, 71)
    sensor = sc.sensors()[0]
    sub = 6
    uu, vv = np.meshgrid((np.arange(res_img * sub) + 0.5) / (res_img * sub),
                         (np.arange(res_img * sub) + 0.5) / (res_img * sub), indexing="xy")
    ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f(mi.Float(uu.ravel().astype(np.float32)),
                                                    mi.Float(vv.ravel().astype(np.float32))), mi.Point2f(0.5, 0.5))
    o = np.stack([np.array(ray.o[a]) for a in range(3)], -1).astype(np.float64)
    dd = np.stack([np.array(ray.d[a]) for a in range(3)], -1).astype(np.float64)
    t = np.linspace(2.2 * half, 5.8 * half, 3601)  # covers the box along the view
    dt = t[1] - t[0]
    tau = np.zeros(len(o))
    for ti, tt in enumerate(t):   # trapezoid rule; the integrand is piecewise smooth
        p = o + tt * dd
        pi_ = (Winv @ np.c_[p, np.ones(len(p))].T).T[:, :3]
        wgt = 0.5 if ti in (0, len(t) - 1) else 1.0
        tau += wgt * dt * trilinear_reference(pi_, lookup) * scale * sigma_t
    T = np.exp(-tau).reshape(res_img, sub, res_img, sub).mean(axis=(1, 3))
    got = img[..., 1]
    n = spp_call * calls
    sdv = np.sqrt(np.maximum(T * (1 - T), 1e-6) / n)
    z = (got - T) / sdv
    check("VDB transmittance image vs exp(-integral of our density)",
          float(np.sqrt(np.mean(z ** 2))) < 1.5 and float(np.abs(z).max()) < 5,
          {"pixels": res_img * res_img, "spp": n, "T_min": float(T.min()), "T_mean": float(T.mean()),
           "mean_diff": float((got - T).mean()), "max_abs_diff": float(np.abs(got - T).max()),
           "rms_z": float(np.sqrt(np.mean(z ** 2))), "max_abs_z": float(np.abs(z).max())})

    if args.json:
        atomic_write(args.json, json.dumps(report, indent=2) + "\n")
    print("all checks passed" if ok else "SOME CHECKS FAILED", flush=True)
    if not ok:
        sys.exit(1)


def _has_pyopenvdb():
    try:
        import pyopenvdb  # noqa: F401
        return True
    except ImportError:
        return False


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
    ap.add_argument("--vdb-python", default=None,
                    help="a python3 with pyopenvdb, used to read VDB files when this one lacks it "
                         f"(default {VDB_PYTHON_DEFAULT})")
    ap.add_argument("--rr-depth", type=int, default=None,
                    help="Mitsuba's rr_depth: the depth where Russian roulette starts (default 5); "
                         "unbiased either way, it changes only noise and speed")
    ap.add_argument("--sampler", default="independent",
                    help="Mitsuba sampler (independent, stratified, multijitter, ldsampler, ...); each "
                         "mi.render call is seeded anew, so the passes stay independent and their spread "
                         "still estimates the error")
    ap.add_argument("--measure", type=int, default=0, metavar="SPP",
                    help="only time SPP samples per pixel (after one warm-up call) and exit")
    args = ap.parse_args()

    import yaml
    with open(args.scene, "rb") as f:
        scene_bytes = f.read()
    scene = yaml.safe_load(scene_bytes)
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
    name = os.path.splitext(os.path.basename(args.output))[0]
    work = args.work_dir or os.path.join(tempfile.gettempdir(), "spbpm-make-reference", name)
    os.makedirs(work, exist_ok=True)

    media_info = {}
    mdict = convert(scene, mdepth, args.spp_per_call, scene_dir=scene_dir, vol_dir=work,
                    vdb_python=args.vdb_python, media_info=media_info, rr_depth=args.rr_depth,
                    sampler=args.sampler)
    integrator = mdict["integrator"]["type"]
    mscene = mi.load_dict(mdict)

    if args.measure:
        mi.render(mscene, seed=999999, spp=args.spp_per_call)  # warm-up: JIT compilation
        t0 = time.time()
        n = 0
        while n < args.measure:
            mi.render(mscene, seed=999998 - n, spp=args.spp_per_call)
            n += args.spp_per_call
        dt = time.time() - t0
        print(f"{integrator}: {n} spp in {dt:.1f} s on {args.threads} thread(s): {n / dt:.3f} spp/s", flush=True)
        return

    # The passes kept in 'work' are only valid for the same scene (and VDB
    # files): refuse to mix them with passes of a changed scene.
    h = hashlib.sha256(scene_bytes)
    for mname, m in sorted((scene.get("media") or {}).items()):
        if isinstance(m, dict) and m.get("type") == "vdb":
            with open(os.path.join(scene_dir, m["file"]), "rb") as f:
                h.update(f.read())
    fingerprint = h.hexdigest()
    fp_file = os.path.join(work, "scene.sha256")
    if os.path.exists(fp_file):
        old = open(fp_file).read().strip()
        if old != fingerprint:
            sys.exit(f"{work} holds passes of a different version of the scene (or its VDB files); "
                     "remove that folder or give another --work-dir")
    else:
        atomic_write(fp_file, fingerprint + "\n")
    json_path = os.path.splitext(args.output)[0] + ".json"
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)

    tag = f"s{seed}-d{mdepth}-spp{args.spp_per_pass}x{args.spp_per_call}-{variant}"
    if integrator != "path":
        tag += "-" + integrator
    if args.rr_depth is not None:
        tag += f"-rr{args.rr_depth}"
    if args.sampler != "independent":
        tag += "-" + args.sampler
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
            "integrator": integrator,
            "mitsuba_max_depth": mdepth,
            "mitsuba_rr_depth": args.rr_depth if args.rr_depth is not None else 5,
            "rfilter": "box",
            "sampler": args.sampler,
            "spp_per_call": args.spp_per_call,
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
            "scene_sha256": fingerprint,
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        }
        if media_info:
            info["media"] = {k: {kk: vv for kk, vv in v.items() if kk != "vol"} for k, v in media_info.items()}
        atomic_write(json_path, json.dumps(info, indent=2) + "\n")
        if err:
            print(f"  after {len(passes)} passes ({info['spp']} spp, {seconds:.0f} s): "
                  f"estimated_error {err['passes']:.5f} (halves: {err['halves']:.5f})", flush=True)
        if args.png:
            bmp = mi.Bitmap(mean).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True)
            bmp.write(args.png)

    print(f"wrote {args.output} and {json_path}", flush=True)


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--vdb-dump":
        vdb_dump_main(sys.argv[2:])
        sys.exit(0)
    if len(sys.argv) > 1 and sys.argv[1] == "--vdb-make-test":
        vdb_make_test_main(sys.argv[2:])
        sys.exit(0)
    try:
        if len(sys.argv) > 1 and sys.argv[1] == "--validate-media":
            validate_media_main(sys.argv[2:])
        else:
            main()
    except SceneError as e:
        sys.exit(f"scene error: {e}")
