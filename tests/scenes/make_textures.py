#!/usr/bin/env python3
"""Writes the texture test files of tests/scenes/textures/: grid.png (16 x 8,
8-bit sRGB RGB), grey.png (8 x 8, one 8-bit channel), linear.exr (8 x 4, float
RGB), sky.exr (32 x 16, a latitude-longitude sky with a sun), bright.exr (2 x 2, one texel of 2: too bright for a reflectance),
normals.png (32 x 32, 8-bit raw RGB: the normal map of an egg-crate of bumps, tilts up to 40 degrees), and a
quad with texture coordinates as quad-uv.obj and quad-uv.ply. Mitsuba 3 writes
the images (pip install mitsuba); the values are seeded, so the files are the
same at every run. tests/scenes/mitsuba/textures.xml and uv-probe.xml use them,
and bench/references/probe_textures.py looks them up with Mitsuba.

    python3 tests/scenes/make_textures.py
"""
import os

import numpy as np

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "textures")


def main():
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    os.makedirs(HERE, exist_ok=True)
    rng = np.random.default_rng(19)
    grid = rng.integers(10, 246, size=(8, 16, 3), dtype=np.uint8)
    mi.Bitmap(grid, pixel_format=mi.Bitmap.PixelFormat.RGB).write(os.path.join(HERE, "grid.png"))
    grey = rng.integers(0, 256, size=(8, 8, 1), dtype=np.uint8)
    mi.Bitmap(grey, pixel_format=mi.Bitmap.PixelFormat.Y).write(os.path.join(HERE, "grey.png"))
    linear = rng.uniform(0.02, 0.98, size=(4, 8, 3)).astype(np.float32)
    mi.Bitmap(linear, pixel_format=mi.Bitmap.PixelFormat.RGB).write(os.path.join(HERE, "linear.exr"))
    # a sky: blue above, brown below, a small sun of 3 x 2 texels
    sky = np.zeros((16, 32, 3), dtype=np.float32)
    for y in range(16):
        up = 1 - y / 15
        sky[y, :] = [0.3 + 0.5 * (1 - up), 0.4 + 0.3 * up, 0.3 + 0.9 * up] if y < 8 else [0.25, 0.18, 0.1]
    sky += rng.uniform(0, 0.05, size=sky.shape).astype(np.float32)
    sky[3:5, 20:23] = [60, 55, 45]
    mi.Bitmap(sky, pixel_format=mi.Bitmap.PixelFormat.RGB).write(os.path.join(HERE, "sky.exr"))
    bright = np.full((2, 2, 3), 0.5, dtype=np.float32)
    bright[1, 0] = [0.5, 2.0, 0.5]
    mi.Bitmap(bright, pixel_format=mi.Bitmap.PixelFormat.RGB).write(os.path.join(HERE, "bright.exr"))
    # the normals of the height h = 0.067 sin(4 pi u) sin(4 pi v), n ~ (-dh/du, -dh/dv, 1), stored as (n + 1) / 2
    u = (np.arange(32) + 0.5) / 32
    uu, vv = np.meshgrid(u, u)
    dhdu = 0.067 * 4 * np.pi * np.cos(4 * np.pi * uu) * np.sin(4 * np.pi * vv)
    dhdv = 0.067 * 4 * np.pi * np.sin(4 * np.pi * uu) * np.cos(4 * np.pi * vv)
    n = np.stack([-dhdu, -dhdv, np.ones_like(uu)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    encoded = np.round((n + 1) / 2 * 255).astype(np.uint8)
    mi.Bitmap(encoded, pixel_format=mi.Bitmap.PixelFormat.RGB).write(os.path.join(HERE, "normals.png"))
    # a unit quad in z = 0, front +z, whose uv is neither its position nor its barycentrics
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    uvs = [(0.1, 0.2), (0.9, 0.1), (0.8, 0.95), (0.05, 0.7)]
    with open(os.path.join(HERE, "quad-uv.obj"), "w") as f:
        f.write("# tests/scenes/make_textures.py\n")
        for x, y in corners:
            f.write(f"v {x} {y} 0\n")
        for u, v in uvs:
            f.write(f"vt {u} {v}\n")
        f.write("f 1/1 2/2 3/3 4/4\n")
    with open(os.path.join(HERE, "quad-uv.ply"), "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment tests/scenes/make_textures.py\nelement vertex 4\n"
                "property float x\nproperty float y\nproperty float z\nproperty float s\nproperty float t\n"
                "element face 2\nproperty list uchar int vertex_indices\nend_header\n")
        for (x, y), (u, v) in zip(corners, uvs):
            f.write(f"{x} {y} 0 {u} {v}\n")
        f.write("3 0 1 2\n3 0 2 3\n")


if __name__ == "__main__":
    main()
