"""spbpm.render and spbpm.Renderer: the image, its layers and error, the
record; the same image as the command's; progress, stopping, the GIL."""
import json
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import spbpm


def test_render_gives_the_image_its_layers_error_and_record(small_box):
    scene = spbpm.load(str(small_box))
    result = spbpm.render(scene, iterations=64, method="sync", threads=2)
    assert result.image.shape == (24, 32, 3) and result.image.dtype == np.float32
    assert np.isfinite(result.image).all() and result.image.mean() > 0
    assert set(result.layers) == {"direct", "indirect"}
    np.testing.assert_allclose(sum(result.layers.values()), result.image, rtol=1e-5, atol=1e-6)
    assert result.error.shape == (24, 32) and np.isfinite(result.error).all()
    assert result.stats["iterations"] == 64 and result.stats["stop_reason"] == "iterations"
    assert result.stats["method"] == "sync" and result.stats["threads"] == 2
    assert result.estimated_error == result.stats["estimated_error"] > 0
    assert result.history[-1]["iterations"] == 64


def test_the_image_is_the_commands_for_the_same_seed_and_iterations(small_box, tmp_path):
    out = tmp_path / "cli.exr"
    subprocess.run([spbpm.command(), "render", str(small_box), "-o", str(out), "--iterations", "70", "--method",
                    "sync", "--seed", "5", "-q"], check=True)
    result = spbpm.render(spbpm.load(str(small_box)), iterations=70, method="sync", seed=5,
                          output=tmp_path / "py.exr")
    cli = spbpm.read_exr(str(out))
    np.testing.assert_array_equal(result.image, cli[""])
    np.testing.assert_array_equal(result.layers["indirect"], cli["indirect"])
    np.testing.assert_array_equal(result.error, cli["error.Y"])
    # The outputs written from Python are the command's too.
    np.testing.assert_array_equal(spbpm.read_exr(str(tmp_path / "py.exr"))[""], cli[""])
    assert (tmp_path / "py.png").exists()
    assert json.loads((tmp_path / "py.json").read_text())["iterations"] == 70


def test_iterations_in_several_runs_make_the_image_of_one(small_box):
    scene = spbpm.load(str(small_box), method="sync", seed=3)
    renderer = spbpm.Renderer(scene)
    assert renderer.iterations == 0 and renderer.estimated_error is None and renderer.error() is None
    renderer.iterate(1)
    renderer.iterate(4)
    first = renderer.image()
    renderer.iterate(15)
    assert renderer.iterations == 20
    once = spbpm.render(scene, iterations=20)
    np.testing.assert_array_equal(renderer.image(), once.image)
    assert not np.array_equal(first, once.image)
    with pytest.raises(ValueError):
        renderer.iterate(0)


def test_run_goes_to_the_settings_limits_or_its_own(small_box):
    renderer = spbpm.Renderer(spbpm.load(str(small_box)), iterations=8)
    renderer.run()
    assert renderer.iterations == 8
    renderer.run(iterations=24)
    assert renderer.iterations == 24 and renderer.stats()["stop_reason"] == "iterations"
    renderer.run(time_limit=renderer.seconds + 1.5, iterations=10**9)
    assert renderer.stats()["stop_reason"] == "time_limit" and renderer.iterations > 24
    # Its limits are read and checked as settings are.
    with pytest.raises(spbpm.SceneError) as error:
        renderer.run(time_limit=float("nan"))
    assert (error.value.file, error.value.key) == ("spbpm.Renderer.run", "time_limit")
    with pytest.raises(TypeError, match="max_depth"):
        renderer.run(max_depth=3)


def test_the_progress_callback_sees_the_render_and_may_stop_it(small_box):
    renderer = spbpm.Renderer(spbpm.load(str(small_box)), method="sync")
    seen = []

    def progress(info):
        seen.append(info)
        # Between phases the film is whole: the callback may read it.
        assert renderer.image().shape == (24, 32, 3)
        return info["seconds"] < 2.5  # False stops

    renderer.run(progress=progress, time_limit=60)
    assert renderer.stats()["stop_reason"] == "interrupted"
    assert 2 <= len(seen) and 2.5 <= seen[-1]["seconds"] < 30
    assert seen[-1]["iterations"] == renderer.iterations
    assert {"estimated_error", "accuracy", "time_limit", "forward_rays", "line"} <= set(seen[-1])


def test_an_exception_in_the_callback_stops_the_render_and_is_raised(small_box):
    renderer = spbpm.Renderer(spbpm.load(str(small_box)))

    class Stop(Exception):
        pass

    def progress(info):
        raise Stop("enough")

    started = time.monotonic()
    with pytest.raises(Stop, match="enough"):
        renderer.run(progress=progress, time_limit=60)
    assert time.monotonic() - started < 20
    assert renderer.iterations > 0  # kept: the renderer goes on from there
    renderer.iterate(2)


def test_ctrl_c_stops_the_render_with_keyboard_interrupt(small_box):
    renderer = spbpm.Renderer(spbpm.load(str(small_box)))
    timer = threading.Timer(1.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        renderer.run(time_limit=60)
    timer.join()
    assert time.monotonic() - started < 20
    assert renderer.stats()["stop_reason"] == "interrupted" and renderer.iterations > 0


def test_the_gil_is_released_while_rendering(small_box):
    scene = spbpm.load(str(small_box), threads=1)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        started = time.monotonic()
        spbpm.render(scene, time_limit=2)
        ended = time.monotonic()
    finally:
        done.set()
        ticker.join()
    # Held for a phase (about a second), the GIL would stop the ticks that long.
    during = [t for t in ticks if started <= t <= ended]
    gaps = np.diff([started] + during + [ended])
    assert ended - started > 1.5 and len(during) > 100 and gaps.max() < 0.3


def test_a_renderer_rendering_in_one_thread_refuses_another(small_box):
    renderer = spbpm.Renderer(spbpm.load(str(small_box)))
    worker = threading.Thread(target=renderer.run, kwargs={"time_limit": 3})
    worker.start()
    time.sleep(1)
    with pytest.raises(RuntimeError, match="rendering"):
        renderer.image()
    with pytest.raises(RuntimeError, match="rendering already"):
        renderer.iterate(1)
    worker.join()
    assert renderer.image().shape == (24, 32, 3)
