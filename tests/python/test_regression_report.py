"""The morning after a regression run (issue 22's done-when): a queue with one
job deliberately broken (the Cornell box's red wall 10 % darker) gives a report
whose pictures show where that job differs, a JUnit file that a CI tool's parser
reads, references that `update-references` promotes only from passing jobs,
a trend over runs, and live previews that update while a render runs."""
import base64
import io
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import time

import junitparser
import numpy as np
import pytest
from PIL import Image

import spbpm

from conftest import ROOT

RED = "[0.570068, 0.0430135, 0.0443706]"
RED_DARKER = "[0.5130612, 0.03871215, 0.03993354]"  # 10 % less


def cornell_box(path, size, red=RED):
    text = (ROOT / "scenes" / "cornell-box" / "scene.yaml").read_text()
    text = text.replace("width: 256\n  height: 256", f"width: {size}\n  height: {size}")
    assert RED in text and f"width: {size}" in text
    path.write_text(text.replace(RED, red))
    return path


def run_command(*args):
    return subprocess.run([spbpm.command(), *map(str, args)], capture_output=True, text=True)


@pytest.fixture(scope="module")
def night(tmp_path_factory):
    """A 32 x 32 reference at 1.5 %, then the queue: `good` and `darker-red`
    rendered to 2.5 % and checked (each has a copy of the reference of its own,
    so that promoting one leaves the other's)."""
    d = tmp_path_factory.mktemp("night")
    cornell_box(d / "box.yaml", 32)
    cornell_box(d / "box-darker-red.yaml", 32, RED_DARKER)
    made = run_command("render", d / "box.yaml", "-o", d / "refs" / "good.exr", "--accuracy", "0.015", "-q")
    assert made.returncode == 0, made.stderr
    for name in ("darker-red",):
        for ext in (".exr", ".json"):
            shutil.copy(d / "refs" / ("good" + ext), d / "refs" / (name + ext))
    (d / "queue.yaml").write_text("""output_dir: out
defaults: {accuracy: 0.025, time_limit: 120}
jobs:
  - {name: good, scene: box.yaml, reference: refs/good.exr}
  - {name: darker-red, scene: box-darker-red.yaml, reference: refs/darker-red.exr}
""")
    result = spbpm.batch(d / "queue.yaml", check=True, junit=d / "junit.xml", quiet=True)
    assert result.returncode == 5  # a regression
    return d


def pictures_of(report, job):
    """The data: URI PNGs of a job's comparison, by caption, as RGB arrays."""
    card = re.search(r'<section class="job [a-z]+"><h2>' + re.escape(job) + r" .*?</section>", report, re.S).group(0)
    found = {}
    for src, caption in re.findall(r'<figure><img alt="[^"]*" src="data:image/png;base64,([^"]+)"><figcaption>([^<]*)', card):
        found[caption.split(" ")[0]] = np.asarray(Image.open(io.BytesIO(base64.b64decode(src))).convert("RGB"), dtype=float)
    return card, found


def test_the_report_shows_where_the_broken_job_differs(night):
    report = (night / "out" / "report.html").read_text()
    assert "http" not in report.replace("http://www.w3.org/2000/svg", "")  # self-contained: nothing fetched
    reference = spbpm.read_exr(night / "refs" / "good.exr")[""]
    red_wall = (reference[..., 0] > 3 * reference[..., 1]) & (reference[..., 0] > 0.05)
    assert red_wall.sum() > 60  # the wall is seen: about a sixth of the film
    share_blue = {}
    for job in ("good", "darker-red"):
        card, pictures = pictures_of(report, job)
        assert set(pictures) == {"render", "reference", "|render", "error"}, pictures.keys()
        error_map = pictures["error"]
        assert error_map.shape == (32, 32, 3)
        blue = error_map[..., 2] - error_map[..., 0] > 90  # the scale from -4 to about -1.7 expected errors
        share_blue[job] = (blue[red_wall].mean(), blue[~red_wall].mean())
    # The darker wall is blue, most of all (the light it reflects is darker
    # too, so less so the box beside it); the correct render's map is noise,
    # which is below -1.7 on 4.5 % of the pixels.
    wall, elsewhere = share_blue["darker-red"]
    assert wall > 0.6 and wall > 3 * elsewhere, share_blue
    assert max(share_blue["good"]) < 0.1, share_blue
    assert re.search(r'<section class="job regression"><h2>darker-red', report)
    assert "<b>regression</b>" in pictures_of(report, "darker-red")[0]
    assert "agrees: " in pictures_of(report, "good")[0]


def test_the_junit_report_reads_in_a_ci_parser(night):
    xml = junitparser.JUnitXml.fromfile(str(night / "junit.xml"))
    suites = list(xml)
    assert len(suites) == 1 and suites[0].name == "queue"
    suite = suites[0]
    assert (suite.tests, suite.failures, suite.errors, suite.skipped) == (2, 1, 0, 0)
    cases = {case.name: case for case in suite}
    assert cases["good"].is_passed and cases["good"].time > 0
    (failure,) = cases["darker-red"].result
    assert isinstance(failure, junitparser.Failure) and failure.type == "regression"
    assert "against the reference, at most" in failure.message
    assert "box-darker-red.yaml" in cases["darker-red"].system_out


def test_the_report_opens_in_headless_chromium_with_its_pictures(night):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    assert chromium, "no Chromium on the PATH: scripts/install-deps.sh --test installs it"
    build = pathlib.Path(os.environ.get("SPBPM_TEST_BUILD_DIR", night))
    shot = build / "regression-report-screenshot.png"  # kept, to look at
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--window-size=1200,2400"]
    url = (night / "out" / "report.html").as_uri()
    dom = subprocess.run(["timeout", "120", chromium, *flags, "--dump-dom", url], capture_output=True, text=True).stdout
    assert dom.count("<figure>") == 8 and dom.count('class="legend"') == 2
    subprocess.run(["timeout", "120", chromium, *flags, f"--screenshot={shot}", url], capture_output=True, check=True)
    pixels = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    # The error map's darkest blue (z <= -4: rgb(5, 48, 97)) fills the darker
    # wall's pixels, each drawn 7.5 screen pixels wide.
    darkest = (np.abs(pixels - [5, 48, 97]).sum(axis=2) < 12).sum()
    assert darkest > 2000, darkest


def test_update_references_promotes_passing_jobs_only(night):
    """(After the report's tests: it changes the references.)"""
    d = night
    before = (d / "refs" / "darker-red.exr").read_bytes()
    promoted = run_command("batch", "update-references", d / "queue.yaml")
    assert promoted.returncode == 4, promoted.stdout + promoted.stderr
    assert "good                 promoted" in promoted.stdout
    assert "darker-red           kept: REGRESSION" in promoted.stdout
    assert (d / "refs" / "good.exr").read_bytes() == (d / "out" / "good.exr").read_bytes()
    assert json.loads((d / "refs" / "good.json").read_text()) == json.loads((d / "out" / "good.json").read_text())
    assert (d / "refs" / "darker-red.exr").read_bytes() == before
    # A change meant to alter the image: promoted on request, after which the check passes.
    accepted = run_command("batch", "update-references", d / "queue.yaml", "--accept-regressions")
    assert accepted.returncode == 0, accepted.stdout + accepted.stderr
    assert spbpm.batch(d / "queue.yaml", check=True, quiet=True).returncode == 0


def test_a_rerun_adds_to_the_trend(tmp_path, small_box):
    (tmp_path / "queue.yaml").write_text(f"""output_dir: out
jobs:
  - {{name: box, scene: {small_box}, iterations: 70, method: sync}}
""")
    for _ in range(2):
        assert spbpm.batch(tmp_path / "queue.yaml", rerun=True, quiet=True).returncode == 0
    points = [json.loads(line) for line in (tmp_path / "out" / "trend.jsonl").read_text().splitlines()]
    assert [p["job"] for p in points] == ["box", "box"]
    assert all(p["iterations"] == 70 and p["commit"] == points[0]["commit"] for p in points)
    log = (tmp_path / "out" / "box.log").read_text()
    assert log.count("job box, attempt") == 2 and "resuming" not in log  # rendered again from its first iteration
    report = (tmp_path / "out" / "report.html").read_text()
    assert "Over the last 2 runs" in report and report.count('class="trend"') >= 2  # the section and its charts


def preview_iterations(path):
    """The iterations in the preview's header, checking that its image reads
    whole; None when there is none (not yet, or removed at the end)."""
    try:
        iterations = int(spbpm.exr_metadata(path)["spbpm:iterations"])
        assert spbpm.read_exr(path)[""].ndim == 3
        return iterations
    except (RuntimeError, OSError):
        return None


def test_the_preview_updates_while_a_render_runs(tmp_path, small_box):
    out = tmp_path / "out.exr"
    preview = tmp_path / "out.preview.exr"
    with subprocess.Popen([spbpm.command(), "render", small_box, "-o", out, "--time-limit", "8", "--method", "sync",
                           "--preview-interval", "0.5", "--progress", "json"], stdout=subprocess.PIPE, text=True) as render:
        seen, failed_reads = [], 0
        while render.poll() is None:
            n = preview_iterations(preview)
            if n is None:
                failed_reads += preview.exists() and render.poll() is None  # there, yet not whole: not atomic
            elif not seen or n != seen[-1]:
                seen.append(n)
                # Written before the EXR (and removed after it, at the end).
                assert (tmp_path / "out.preview.png").exists() or not preview.exists()
            time.sleep(0.2)
        lines = [json.loads(line) for line in render.stdout.read().splitlines()]
    assert render.returncode == 0
    assert len(seen) >= 4 and seen == sorted(seen), seen
    assert failed_reads <= 1, failed_reads  # at most the final removal, between two checks
    assert not preview.exists() and out.exists()  # the final outputs replace it
    # --progress json: one object a line, the last (only) with the stop reason.
    assert len(lines) >= 5 and all(line["stop_reason"] is None for line in lines[:-1])
    assert lines[-1]["stop_reason"] == "time_limit" and lines[-1]["iterations"] >= seen[-1]
    assert [line["iterations"] for line in lines] == sorted(line["iterations"] for line in lines)
    assert set(lines[-1]) == {"seconds", "iterations", "estimated_error", "target", "seconds_left", "rays", "stop_reason"}


def test_a_rerun_stopped_by_a_signal_goes_on_where_it_stopped(tmp_path, small_box):
    (tmp_path / "queue.yaml").write_text(f"""output_dir: out
checkpoint_interval: 1
jobs:
  - {{name: first, scene: {small_box}, iterations: 70, method: sync}}
  - {{name: second, scene: {small_box}, time_limit: 12, method: sync}}
""")
    queue = tmp_path / "queue.yaml"
    assert spbpm.batch(queue, quiet=True).returncode == 0
    with subprocess.Popen([spbpm.command(), "batch", queue, "--rerun"], stdout=subprocess.DEVNULL) as batch:
        deadline = time.monotonic() + 60
        while (tmp_path / "out" / "second.log").read_text().count("job second, attempt") < 2:
            assert batch.poll() is None and time.monotonic() < deadline, "the rerun never reached its second job"
            time.sleep(0.2)
        time.sleep(3)  # a checkpoint or two into the second job's rerender
        batch.send_signal(signal.SIGINT)
    assert batch.returncode == 128 + signal.SIGINT
    assert spbpm.batch(queue, rerun=True, quiet=True).returncode == 0
    first = (tmp_path / "out" / "first.log").read_text()
    second = (tmp_path / "out" / "second.log").read_text()
    assert first.count("job first, attempt") == 2  # once, then once in the rerun; not a third time
    assert not (tmp_path / "out" / ".spbpm" / "rerun").exists()  # the rerun is complete
    assert second.count("job second, attempt") == 3 and second.count("resuming from the checkpoint") == 1
    points = [json.loads(line)["job"] for line in (tmp_path / "out" / "trend.jsonl").read_text().splitlines()]
    assert points == ["first", "second", "first", "second"]


def test_batch_status_names_the_preview_of_the_running_job(tmp_path, small_box):
    (tmp_path / "queue.yaml").write_text(f"""output_dir: out
preview_interval: 1
jobs:
  - {{name: box, scene: {small_box}, time_limit: 8, method: sync}}
""")
    with subprocess.Popen([spbpm.command(), "batch", tmp_path / "queue.yaml"], stdout=subprocess.DEVNULL) as batch:
        seen, named = [], False
        while batch.poll() is None:
            (row,) = spbpm.batch_status(tmp_path / "queue.yaml")["jobs"]
            if row["state"] == "running" and row["preview"]:
                named = True
                assert row["preview"] == str(tmp_path / "out" / "box.preview.exr")
                n = preview_iterations(row["preview"])
                if n is not None and (not seen or n > seen[-1]):
                    seen.append(n)
                report = (tmp_path / "out" / "report.html").read_text()
                assert '<a href="box.preview.png"><img alt="box (live preview)" src="box.preview.png">' in report
            time.sleep(0.3)
    assert batch.returncode == 0
    assert named and len(seen) >= 3, seen
    assert not (tmp_path / "out" / "box.preview.exr").exists()
