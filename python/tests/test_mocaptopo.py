"""The Python module against the command line it shares its C++ with.

Run by scripts/test.sh after ctest: PYTHONPATH=build/python python3 -m pytest python/tests.
MOCAPTOPO_CLI names the command line (default: build/bin/mocaptopo); MOCAP_SHARED the shared
samples (default: ../shared beside the project; tests that need them skip without them).
"""
import json
import math
import os
import pathlib
import random
import subprocess

import numpy as np
import pytest

import mocaptopo

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("MOCAPTOPO_CLI", str(ROOT / "build" / "bin" / "mocaptopo"))
SHARED = pathlib.Path(os.environ.get("MOCAP_SHARED", ROOT.parent / "shared"))
needs_shared = pytest.mark.skipif(not (SHARED / "samples").is_dir(), reason=f"no shared samples at {SHARED}")


def cli(*args):
    return subprocess.run([CLI, "-q", *map(str, args)], capture_output=True, text=True, check=True).stdout


def shared_files(*patterns):
    files = []
    for pattern in patterns:
        files += sorted(p for p in (SHARED / "samples").rglob("*") if p.suffix.lower() == pattern)
    return files


def close(a, b, tolerance=1e-9):
    """The same JSON value, numbers within a relative tolerance."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k], tolerance) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(close(x, y, tolerance) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=tolerance, abs_tol=tolerance)
    return a == b


@needs_shared
def test_shared_samples_read_as_info_reports_them():
    checked = 0
    for path in shared_files(".c3d", ".trc", ".bvh"):
        try:
            info = json.loads(cli("info", "--json", "--frame", "0", path))
        except subprocess.CalledProcessError:
            with pytest.raises(mocaptopo.FormatError):
                mocaptopo.read(str(path))
            continue
        recording = mocaptopo.read(str(path))
        assert recording.format == info["format"], path
        assert recording.points.shape == (info["frames"], info["points"], 3), path
        assert recording.rate == info["rate"], path
        assert recording.first_frame == info["first_frame"], path
        assert recording.stated_labels == info["labels"], path
        assert recording.computed_labels == info.get("computed_labels", []), path
        # info gives frame 0 in the file's units; .points are in millimetres (a BVH's as stated).
        scale = recording.file_unit_scale
        for point, xyz in enumerate(info.get("xyz", [])):
            if xyz is None:
                assert np.isnan(recording.points[0, point]).all(), (path, point)
            else:
                assert np.allclose(recording.points[0, point] / scale, xyz, rtol=1e-9, atol=1e-9), (path, point)
        checked += 1
    assert checked >= 40


def test_points_are_a_view_with_nan_where_missing(tmp_path):
    trc = tmp_path / "h.trc"
    cli("synth", "humanoid", "--frames", "120", "--missing", "0.1", "-o", trc)
    recording = mocaptopo.read(str(trc))
    points = recording.points
    assert points.shape == (120, 60, 3)
    assert points.dtype == np.float64  # text holds more digits than float32
    assert not points.flags["OWNDATA"]  # the recording's own samples, not a copy
    missing = np.isnan(points).any(axis=2)
    assert np.isnan(points[missing]).all()  # a missing point is missing on every axis
    info = json.loads(cli("info", "--json", trc))
    assert missing.mean() == pytest.approx(info["missing_fraction"], abs=1e-12)
    del recording  # the array keeps the recording alive
    assert np.isfinite(points[~missing]).all()
    # A float C3D in millimetres holds no more than float32: its points are a float32 view.
    c3d = tmp_path / "h.c3d"
    cli("convert", trc, c3d)
    floats = mocaptopo.read(str(c3d)).points
    assert floats.dtype == np.float32
    assert not floats.flags["OWNDATA"]
    assert np.array_equal(np.isnan(floats), np.isnan(points))
    assert np.allclose(floats[~missing], points[~missing], rtol=1e-6, atol=1e-4)


def test_written_files_read_back(tmp_path):
    trc = tmp_path / "h.trc"
    cli("synth", "humanoid", "--frames", "50", "-o", trc)
    recording = mocaptopo.read(str(trc))
    mocaptopo.write_c3d(recording, str(tmp_path / "h.c3d"))
    mocaptopo.write_trc(recording, str(tmp_path / "again.trc"))
    for name in ("h.c3d", "again.trc"):
        back = mocaptopo.read(str(tmp_path / name))
        assert back.labels == recording.labels
        assert back.rate == recording.rate
        assert np.allclose(back.points, recording.points, atol=1e-3, equal_nan=True), name


def test_a_session_solved_in_python_equals_batch(tmp_path):
    session = tmp_path / "archive" / "subject" / "session1"
    cli("synth", "session", "--seed", "3", "--frames", "150", "-o", session)
    cli("batch", tmp_path / "archive", "-o", tmp_path / "out", "-j", "1")
    from_batch = json.loads((tmp_path / "out" / "subject" / "session1" / "skeleton.json").read_text())
    trials = [mocaptopo.read(str(p)) for p in sorted(session.glob("*.trc"))]
    solution = mocaptopo.solve(trials, str(session / "segments.json"), threads=1)
    assert close(solution.report(), from_batch)
    assert solution.tree == [(e["parent"], e["child"]) for e in from_batch["edges"]]
    for trial in ("rom", "steps"):
        assert solution.bvh(trial) == (tmp_path / "out" / "subject" / "session1" / f"{trial}.bvh").read_text()
    solution.write_bvh("rom", str(tmp_path / "rom.bvh"))
    assert (tmp_path / "rom.bvh").read_text() == solution.bvh("rom")
    assert solution.bvh(0) == solution.bvh("reach")  # trials in the order given: reach, rom, steps, wave
    edge = solution.edges[0]
    assert {"parent", "child", "weight", "confidence", "alternatives", "undetermined"} <= edge.keys()
    path = solution.joint_path("rom", solution.tree[0][1])
    rom_frames = mocaptopo.read(str(session / "rom.trc")).points.shape[0]
    assert path.shape == (rom_frames, 3) and np.isfinite(path).all()


def test_segments_as_a_dict_or_a_preset(tmp_path):
    trc = tmp_path / "h.trc"
    cli("synth", "humanoid", "--frames", "200", "-o", trc, "--map", tmp_path / "map.json")
    segments = json.loads((tmp_path / "map.json").read_text())["segments"]
    recording = mocaptopo.read(str(trc))
    from_dict = mocaptopo.solve(recording, segments, bootstrap_replicas=0)
    from_file = mocaptopo.solve(recording, str(tmp_path / "map.json"), bootstrap_replicas=0)
    assert from_dict.tree == from_file.tree
    assert len(from_dict.tree) == 14


def test_segments_found_in_python_equal_the_command_lines(tmp_path):
    session = tmp_path / "session"
    cli("synth", "session", "--seed", "4", "--frames", "150", "-o", session)
    trials = [session / f"{t}.trc" for t in ("rom", "reach", "wave", "steps")]
    found = mocaptopo.segments([mocaptopo.read(str(t)) for t in trials])
    cli("segments", *trials, "-o", tmp_path / "found.json")
    written = json.loads((tmp_path / "found.json").read_text())
    assert found["segments"] == written["segments"]
    assert found["left_out"] == written["left_out"]
    groups = lambda m: sorted(sorted(labels) for labels in m.values())
    assert groups(found["segments"]) == groups(json.loads((session / "segments.json").read_text())["segments"])
    recordings = [mocaptopo.read(str(t)) for t in trials]
    by_map = mocaptopo.solve(recordings, found["segments"])
    by_auto = mocaptopo.solve(recordings, "auto")
    assert sorted(by_map.tree) == sorted(by_auto.tree) and len(by_auto.tree) == 14
    assert by_auto.report()["segments_found"]["segments"] == found["segments"]
    assert len(mocaptopo.segments(recordings[0], segments_count=5)["segments"]) <= 5


@needs_shared
def test_computed_points_are_left_out_as_the_command_line_does(tmp_path):
    pig = SHARED / "samples/c3d/PiG/PiG_Motion3_FF.c3d"
    recording = mocaptopo.read(str(pig))
    assert len(recording.computed_labels) == 36
    assert recording.points.shape[1] == 97  # read whole: .points keep them
    found = mocaptopo.segments([recording])
    cli("segments", pig, "-o", tmp_path / "found.json")
    written = json.loads((tmp_path / "found.json").read_text())
    assert found["segments"] == written["segments"]
    assert found["left_out"] == written["left_out"]
    placed = {label for labels in found["segments"].values() for label in labels}
    assert not placed & set(recording.computed_labels)


def test_errors_are_typed(tmp_path):
    with pytest.raises(mocaptopo.FormatError) as error:
        mocaptopo.read(str(tmp_path / "absent.c3d"))
    assert error.value.file == str(tmp_path / "absent.c3d")
    assert error.value.reason
    (tmp_path / "bad.trc").write_text("PathFileType\t4\nNumFrames\tUnits\n3\tmm\nFrame#\tTime\tA\n\t\tX1\tY1\tZ1\n1\t0\t1\tx\t3\n")
    with pytest.raises(mocaptopo.FormatError) as error:
        mocaptopo.read(str(tmp_path / "bad.trc"))
    assert error.value.place == "line 6"
    assert isinstance(error.value, ValueError)
    trc = tmp_path / "h.trc"
    cli("synth", "humanoid", "--frames", "100", "-o", trc, "--map", tmp_path / "map.json")
    recording = mocaptopo.read(str(trc))
    with pytest.raises(mocaptopo.SolveError) as error:
        mocaptopo.solve(recording, {"Pelvis": ["nothing", "of", "this"]})
    assert error.value.kind == "map_does_not_fit"
    with pytest.raises(TypeError):
        mocaptopo.solve(recording, str(tmp_path / "map.json"), colour="blue")
    with pytest.raises(ValueError):
        mocaptopo.solve(recording, str(tmp_path / "map.json"), model="cubes")
    with pytest.raises(mocaptopo.FormatError):
        mocaptopo.solve(recording, str(tmp_path / "no-such-map.json"))


@needs_shared
def test_damaged_files_raise_and_never_crash(tmp_path):
    """Fuzz-style: shared samples cut short or with bytes overwritten (fixed seeds) either read or
    raise FormatError; the interpreter survives every one."""
    rng = random.Random(7)
    sources = [p for p in shared_files(".c3d", ".trc", ".bvh") if 0 < p.stat().st_size < 2_000_000]
    outcomes = {"read": 0, "raised": 0}
    for k in range(300):
        source = rng.choice(sources)
        data = bytearray(source.read_bytes())
        if rng.random() < 0.5:
            data = data[: rng.randrange(len(data))]
        else:
            for _ in range(rng.randrange(1, 16)):
                if data:
                    data[rng.randrange(len(data))] = rng.randrange(256)
        damaged = tmp_path / f"damaged{k}{source.suffix}"
        damaged.write_bytes(bytes(data))
        try:
            recording = mocaptopo.read(str(damaged))
            assert recording.points.ndim == 3
            outcomes["read"] += 1
        except mocaptopo.FormatError as error:
            assert error.file == str(damaged)
            outcomes["raised"] += 1
        damaged.unlink()
    assert outcomes["raised"] > 0 and outcomes["read"] > 0, outcomes


def test_the_readme_example_runs(tmp_path, monkeypatch):
    """The README's example, as written there, without a display."""
    readme = (ROOT / "README.md").read_text()
    start = readme.index("```python\n") + len("```python\n")
    example = readme[start:readme.index("```", start)]
    c3d = tmp_path / "trial.c3d"
    cli("synth", "humanoid", "--frames", "300", "--c3d", "-o", c3d, "--map", tmp_path / "segments.json")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(example, "README.md", "exec"), {})
    assert (tmp_path / "knee.png").stat().st_size > 1000


def test_long_calls_release_the_gil(tmp_path):
    """Another Python thread runs while solve() works: the counter moves during the call at a
    good part of its free rate (held, the GIL would let it run one 5 ms switch interval at most)."""
    import threading
    import time

    trc = tmp_path / "h.trc"
    cli("synth", "humanoid", "--frames", "1500", "-o", trc, "--map", tmp_path / "map.json")
    recording = mocaptopo.read(str(trc))
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    start, before = time.perf_counter(), ticks[0]
    time.sleep(0.2)  # the main thread idle: the counter's free rate
    rate = (ticks[0] - before) / (time.perf_counter() - start)
    start, before = time.perf_counter(), ticks[0]
    mocaptopo.solve(recording, str(tmp_path / "map.json"), threads=1)
    elapsed, during = time.perf_counter() - start, ticks[0] - before
    done.set()
    counter.join()
    assert elapsed > 0.1, "the solve is too short to tell"
    assert during > 0.3 * rate * elapsed, (during, rate, elapsed)
