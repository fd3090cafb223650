"""spbpm from Python: load scenes, render them, compare and queue renders.

    import spbpm
    scene = spbpm.load("scenes/cornell-box/scene.yaml")
    result = spbpm.render(scene, accuracy=0.05)
    result.image        # H x W x 3 float32, linear RGB

docs/python.md is the guide; every function has its docstring.
"""
from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

_HERE = os.path.dirname(os.path.abspath(__file__))
# An installed package (setup.py) carries the image module, the colour
# configs and the command beside itself; a build folder's finds them where they were built.
if os.path.exists(os.path.join(_HERE, "libspbpm_image_module.so")):
    os.environ.setdefault("SPBPM_IMAGE_MODULE", os.path.join(_HERE, "libspbpm_image_module.so"))
if os.path.isdir(os.path.join(_HERE, "configs")):
    os.environ.setdefault("SPBPM_CONFIG_DIR", os.path.join(_HERE, "configs"))

from . import _spbpm
from ._spbpm import (Comparison, Renderer, Scene, SceneError, batch_status, compare, exr_metadata, load,
                     read_exr, write_exr)

__all__ = ["Scene", "SceneError", "Renderer", "RenderResult", "Comparison", "BatchResult", "load", "render",
           "compare", "read_exr", "write_exr", "exr_metadata", "batch", "batch_status", "command"]

Progress = Callable[[dict], Optional[bool]]
PathLike = Union[str, "os.PathLike[str]"]


def command() -> str:
    """The spbpm command (its path) that spbpm.batch runs."""
    packaged = os.path.join(_HERE, "bin", "spbpm")
    return packaged if os.path.exists(packaged) else _spbpm.command


@dataclasses.dataclass
class RenderResult:
    """What spbpm.render gives back."""

    image: np.ndarray            #: H x W x 3 float32, linear RGB
    layers: dict                 #: light component -> H x W x 3 array; they sum to image
    error: Optional[np.ndarray]  #: per-pixel estimated RMS error of luminance (error.Y), or None before 64 iterations
    stats: dict                  #: the JSON record of the render (OUT.json)

    @property
    def history(self) -> list:
        """The render's history: seconds, iterations, estimated_error, ... about once a second."""
        return self.stats["history"]

    @property
    def estimated_error(self) -> Optional[float]:
        """The estimated relative RMS error of the image (None before 64 iterations)."""
        return self.stats["estimated_error"]


def render(scene: Scene, *, time_limit: Optional[float] = None, accuracy: Optional[float] = None,
           iterations: Optional[int] = None, method: Optional[str] = None, threads: Optional[int] = None,
           seed: Optional[int] = None, integrator: Optional[str] = None, effects: Optional[Sequence[str]] = None,
           progress: Optional[Progress] = None, output: Optional[PathLike] = None, **settings: Any) -> RenderResult:
    """Renders scene to its settings' limits, as `spbpm render` does.

    The arguments given (not None) override the scene's settings, as the
    command's options do; **settings takes any other key of the render block
    (max_depth, groups, map_sharing, photon_budget, ...). progress(info) is
    called about once a second (Renderer.run says with what); returning False
    stops the render, and an exception it raises stops it and is raised here.
    Ctrl-C stops it with KeyboardInterrupt. With output, also writes OUTPUT (the
    EXR), its .png and its .json. The GIL is free while it renders.
    """
    renderer = Renderer(scene, time_limit=time_limit, accuracy=accuracy, iterations=iterations, method=method,
                        threads=threads, seed=seed, integrator=integrator, effects=effects, **settings)
    renderer.run(progress=progress)
    if output is not None:
        renderer.save(os.fspath(output))
    return RenderResult(renderer.image(), renderer.layers(), renderer.error(), renderer.stats())


@dataclasses.dataclass
class BatchResult:
    """How spbpm.batch ended: the command's exit status, and the queue's status after it."""

    returncode: int  #: 0 every job met its target, 3 some fell short (time limit), 4 some failed, 5 --check found a regression
    status: dict     #: batch_status(queue) after the run

    @property
    def ok(self) -> bool:
        return self.returncode == 0


def batch(queue: PathLike, *, dry_run: bool = False, check: bool = False, output_dir: Optional[PathLike] = None,
          backend: Optional[str] = None, junit: Optional[PathLike] = None, rerun: bool = False,
          quiet: bool = False) -> BatchResult:
    """Runs a queue as `spbpm batch QUEUE` does, and waits for it.

    The batch runs in a process of its own, the spbpm command: it renders each
    job in a child process, so that a crash costs that job only, and it owns
    SIGINT and SIGTERM (Ctrl-C checkpoints the running job; running the same
    queue again resumes it, and KeyboardInterrupt is raised once it has
    stopped). junit: a JUnit XML report to write (--junit); rerun: render the
    jobs again from their first iteration (--rerun). quiet: its output is captured, not shown. Raises RuntimeError for
    a queue or options the command rejects (exit status 1 or 2).
    """
    args = [command(), "batch", os.fspath(queue)]
    if dry_run:
        args.append("--dry-run")
    if check:
        args.append("--check")
    if output_dir is not None:
        args += ["--output-dir", os.fspath(output_dir)]
    if backend is not None:
        args += ["--backend", backend]
    if junit is not None:
        args += ["--junit", os.fspath(junit)]
    if rerun:
        args.append("--rerun")
    pipe = subprocess.PIPE if quiet else None
    with subprocess.Popen(args, stdout=pipe, stderr=pipe, text=True) as process:
        try:
            _, errors = process.communicate()
        except KeyboardInterrupt:  # the batch checkpoints its job and stops: wait for it
            process.send_signal(signal.SIGINT)
            process.wait()
            raise
    if process.returncode in (1, 2):
        raise RuntimeError((errors or "").strip() or f"spbpm batch exited with status {process.returncode}")
    status = batch_status(os.fspath(queue), output_dir=None if output_dir is None else os.fspath(output_dir),
                          backend=backend)
    return BatchResult(process.returncode, status)
