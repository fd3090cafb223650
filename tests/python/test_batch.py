"""spbpm.batch and spbpm.batch_status."""
import json
import pathlib

import pytest

import spbpm


@pytest.fixture
def queue(tmp_path, small_box):
    path = tmp_path / "queue.yaml"
    path.write_text(f"""output_dir: out
defaults: {{time_limit: 60, method: sync}}
jobs:
  - {{name: first, scene: {small_box}, iterations: 16}}
  - {{name: second, scene: {small_box}, accuracy: 0.5}}
""")
    return path


def test_batch_status_of_a_queue_not_run_yet(queue):
    status = spbpm.batch_status(str(queue))
    assert status["backend"] == "local" and status["running"] is False
    assert [j["job"] for j in status["jobs"]] == ["first", "second"]
    first, second = status["jobs"]
    assert first["state"] == "pending" and first["error"] is None and first["seconds"] is None
    assert second["accuracy"] == 0.5 and second["seconds_left"] == 60


def test_batch_runs_the_queue_and_its_status_says_so(queue, tmp_path):
    result = spbpm.batch(queue, quiet=True)
    assert result.ok and result.returncode == 0
    jobs = {j["job"]: j for j in result.status["jobs"]}
    assert jobs["first"]["state"] == "done" and jobs["first"]["note"] == "iterations"
    assert jobs["second"]["state"] == "done" and jobs["second"]["note"] == "accuracy"
    assert jobs["second"]["error"] <= 0.5
    assert jobs["first"]["seconds_left"] is None
    image = spbpm.read_exr(jobs["first"]["output"])[""]
    assert image.shape == (24, 32, 3)
    # A job's record says what made it: the batch's command, the job's settings.
    provenance = json.loads(pathlib.Path(jobs["first"]["output"]).with_suffix(".json").read_text())["provenance"]
    assert f"batch {queue}" in provenance["command_line"]
    assert (provenance["settings"]["iterations"], provenance["settings"]["method"]) == (16, "sync")
    assert (tmp_path / "out" / "report.html").exists()


def test_batch_dry_run_renders_nothing(queue, tmp_path):
    assert spbpm.batch(queue, dry_run=True, quiet=True).ok
    assert not (tmp_path / "out" / "first.exr").exists()


def test_a_bad_queue_is_an_error_naming_it(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("jobs: [{name: x}]\n")
    with pytest.raises(RuntimeError, match="bad.yaml"):
        spbpm.batch(bad, quiet=True)
    with pytest.raises(Exception, match="bad.yaml"):
        spbpm.batch_status(str(bad))
