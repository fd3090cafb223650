"""What made a render, in OUT.json and the EXR's header: spbpm's version and
commit, the command line, the host, the times, every file the scene loads with
its SHA-256 (checked here with Python's own hashlib), the effective settings;
`spbpm --version` and `spbpm render --settings`."""
import hashlib
import json
import pathlib
import re
import socket
import subprocess

import spbpm
from conftest import ROOT

TEXTURED = ROOT / "tests" / "scenes" / "mitsuba" / "textures.xml"


def cli(*args):
    return subprocess.run([spbpm.command(), *map(str, args)], check=True, capture_output=True, text=True).stdout


def sha256(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def test_version_names_the_version_and_commit():
    out = cli("--version").strip()
    assert re.fullmatch(r"spbpm \d+\.\d+\.\d+ \(commit ([0-9a-f]{40}(\+changes)?|unknown)\)", out), out


def test_settings_prints_the_effective_settings_and_renders_nothing(tmp_path):
    out = subprocess.run([spbpm.command(), "render", str(TEXTURED), "-D", "res=16", "--settings", "--iterations", "7",
                          "--method", "sync", "--effects", "direct,indirect"],
                         cwd=tmp_path, check=True, capture_output=True, text=True).stdout
    settings = json.loads(out)
    assert (settings["iterations"], settings["method"], settings["effects"]) == (7, "sync", ["direct", "indirect"])
    assert settings == spbpm.load(TEXTURED, defines={"res": "16"}, iterations=7, method="sync",
                                  effects=["direct", "indirect"]).settings
    assert not list(tmp_path.iterdir())


def test_the_record_and_the_header_say_what_made_the_render(tmp_path):
    out = tmp_path / "textured.exr"
    cli("render", TEXTURED, "-D", "res=16", "-o", out, "--iterations", "2", "--seed", "9", "-q")
    record = json.loads(out.with_suffix(".json").read_text())
    p = record["provenance"]
    version = cli("--version").split()[1]
    assert p["spbpm_version"] == version and p["spbpm_commit"] in cli("--version")
    assert p["command_line"].endswith(f"render {TEXTURED} -D res=16 -o {out} --iterations 2 --seed 9 -q")
    assert p["host"] == socket.gethostname()
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", p["started"]) and p["started"] <= p["ended"]
    assert p["settings"]["seed"] == 9 and p["settings"]["iterations"] == 2
    files = {f["path"]: f for f in p["files"]}
    assert p["files"][0]["path"] == str(TEXTURED)
    named = {"grid.png", "linear.exr", "grey.png", "quad-uv.ply"}
    assert named <= {pathlib.Path(f).name for f in files}
    for path, f in files.items():
        assert f["sha256"] == sha256(path) and f["bytes"] == pathlib.Path(path).stat().st_size, path

    header = spbpm.exr_metadata(out)
    assert header["spbpm:version"] == version and header["spbpm:commit"] == p["spbpm_commit"]
    assert header["spbpm:commandLine"] == p["command_line"]
    assert header["spbpm:sceneSha256"] == sha256(TEXTURED)
    assert json.loads(header["spbpm:settings"]) == p["settings"]
    assert json.loads(header["spbpm:files"]) == p["files"] and json.loads(header["spbpm:defines"]) == {"res": "16"}
    assert header["spbpm:iterations"] == 2 and header["spbpm:stopReason"] == "iterations"


def test_a_render_saved_from_python_has_its_provenance(small_box, tmp_path):
    renderer = spbpm.Renderer(spbpm.load(small_box), iterations=3, seed=4)
    renderer.run()
    renderer.save(tmp_path / "box.exr")
    p = json.loads((tmp_path / "box.json").read_text())["provenance"]
    assert p["files"] == [{"path": str(small_box), "sha256": sha256(small_box), "bytes": small_box.stat().st_size}]
    assert p["settings"] == renderer.settings and "pytest" in p["command_line"]
    renderer.iterate(5)  # runs of its own: the record holds the film's iterations, for a replay
    assert renderer.stats()["provenance"]["settings"]["iterations"] == 8
    assert renderer.stats()["provenance"]["settings"]["seed"] == 4


def test_replay_renders_the_same_image_from_the_record_alone(tmp_path):
    first = tmp_path / "first.exr"
    cli("render", TEXTURED, "-D", "res=16", "-o", first, "--iterations", "65", "--method", "sync", "--seed", "3",
        "--max-depth", "5", "--sampler", "stratified", "-q")
    again = tmp_path / "elsewhere" / "again.exr"
    # From another folder, with no scene named: the record says it all.
    subprocess.run([spbpm.command(), "render", "--replay", str(first.with_suffix(".json")), "-o", str(again), "-q"],
                   check=True, cwd=tmp_path)
    a, b = spbpm.read_exr(first), spbpm.read_exr(again)
    assert set(a) == set(b)
    for layer in a:
        assert (a[layer] == b[layer]).all(), layer
    replayed = json.loads(again.with_suffix(".json").read_text())["provenance"]
    original = json.loads(first.with_suffix(".json").read_text())["provenance"]
    assert replayed["settings"] == original["settings"] and replayed["defines"] == {"res": "16"}
    assert replayed["settings"]["sampler"] == "stratified"
    assert replayed["files"] == original["files"]


def test_replay_refuses_a_record_whose_files_have_changed(tmp_path, small_box):
    out = tmp_path / "box.exr"
    cli("render", small_box, "-o", out, "--iterations", "2", "-q")
    small_box.write_text(small_box.read_text().replace("0.885809", "0.8"))
    done = subprocess.run([spbpm.command(), "render", "--replay", str(out.with_suffix(".json")), "-o",
                           str(tmp_path / "again.exr")], capture_output=True, text=True)
    assert done.returncode == 1
    assert f"box.json': provenance.files[0]: '{small_box}' has changed since the render" in done.stderr
    assert not (tmp_path / "again.exr").exists()


def test_replay_names_what_it_cannot_use(tmp_path, small_box):
    record = tmp_path / "old.json"
    record.write_text('{"scene": "x.yaml", "iterations": 3}')
    for args, message in [(["--replay", record], "provenance: the record has none"),
                          (["--replay", tmp_path / "none.json"], "cannot open the file"),
                          ([small_box, "--replay", record], "give a scene file or --replay"),
                          ([], "give a scene file or --replay")]:
        done = subprocess.run([spbpm.command(), "render", *map(str, args), "-o", str(tmp_path / "x.exr")],
                              capture_output=True, text=True)
        assert done.returncode == 1 and message in done.stderr, (args, done.stderr)
