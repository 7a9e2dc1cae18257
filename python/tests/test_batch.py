# SPDX-License-Identifier: Apache-2.0
"""hairmesh.batch: a shot's frames serially and on a Dask LocalCluster give the same bytes,
also when a worker dies in the middle."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import hairmesh
import hairmesh.batch as hb

distributed = pytest.importorskip("distributed", reason="dask[distributed] runs the frames")

FRAMES = 20


def make_shot(tmp_path, data_dir, out):
    shot = {
        "version": 1,
        "mesh": str(data_dir / "short_cut.hmesh"),
        "frames": {"start": 1, "count": FRAMES},
        "deformation": {"type": "wave", "amplitude": 0.3, "wavelength": 8.0, "period": 24},
        "grow": {"count": 200, "seed": 7, "points_per_strand": 6},
        "style": {"seed": 3, "operations": [{"type": "frizz", "amplitude": 0.05}]},
        "exporter": {"plugin": "hair"},
        "outputs": f"{out}/frame_%04d.hair",
    }
    path = tmp_path / f"{out}.json"
    path.write_text(json.dumps(shot))
    return path


def read_outputs(folder):
    return {p: (folder / p).read_bytes() for p in sorted(os.listdir(folder))}


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def serial(tmp_path_factory, request):
    data_dir = request.getfixturevalue("data_dir")
    tmp = tmp_path_factory.mktemp("serial")
    results = hb.run_shot(make_shot(tmp, data_dir, "serial"))
    assert [r["frame"] for r in results] == list(range(1, FRAMES + 1))
    outputs = read_outputs(tmp / "serial")
    assert len(outputs) == FRAMES
    # The frames differ (the wave moves the mesh), so equality below means something.
    assert len(set(outputs.values())) == FRAMES
    return outputs


@pytest.fixture(scope="module")
def data_dir():
    from pathlib import Path
    return Path(__file__).resolve().parents[2] / "examples" / "data"


def test_local_cluster_equals_serial(client, serial, tmp_path, data_dir):
    assert len(client.scheduler_info()["workers"]) == 2
    results = hb.run_shot(make_shot(tmp_path, data_dir, "dask"), client=client)
    assert len(results) == FRAMES
    assert list(read_outputs(tmp_path / "dask").values()) == list(serial.values())


def test_killed_worker_is_retried_and_output_identical(client, serial, tmp_path, data_dir):
    marker = tmp_path / "killed.pid"
    pids = set(client.run(os.getpid).values())
    # The first attempt at frame 9 ends its worker process at once (os._exit, as a kill).
    fault = f"9:{marker}"

    def arm():  # sent by value: it sets the variable in each worker process itself
        os.environ["HAIRMESH_BATCH_FAULT"] = fault

    def disarm():
        os.environ.pop("HAIRMESH_BATCH_FAULT", None)

    client.run(arm)
    try:
        results = hb.run_shot(make_shot(tmp_path, data_dir, "faulty"), client=client)
    finally:
        client.run(disarm)
    assert marker.exists() and int(marker.read_text()) in pids  # a worker did die
    assert [r["frame"] for r in results] == list(range(1, FRAMES + 1))
    assert list(read_outputs(tmp_path / "faulty").values()) == list(serial.values())
    assert not [p for p in os.listdir(tmp_path / "faulty") if ".tmp." in p]


def test_shot_validation_and_command_line(tmp_path, data_dir, serial):
    for bad, why in [({"frames": {"count": 0}}, "positive integer count"),
                     ({"colour": 1}, "unknown key"),
                     ({"outputs": "same.hair"}, "each frame differently"),
                     ({"deformation": {"type": "twist"}}, "wave"),
                     ({"grow": {"count": 10, "speed": 2}}, "grow must be")]:
        shot = json.loads(make_shot(tmp_path, data_dir, "v").read_text())
        shot.update(bad)
        with pytest.raises(ValueError, match=why):
            hb.load_shot(shot)
    path = make_shot(tmp_path, data_dir, "cli")
    shot = json.loads(path.read_text())
    # roots "rest" (the default): grown once on the rest pose, re-traced through the frame's
    # pose, then styled; "frame": grown on the pose. Checked against the same public calls.
    rest = dict(json.loads(path.read_text()), frames=[2], outputs=str(tmp_path / "r%d.hair"))
    moving = dict(rest, roots="frame", outputs=str(tmp_path / "m%d.hair"))
    hb.run_shot(rest)
    hb.run_shot(moving)
    mesh = hairmesh.HairMesh.load(rest["mesh"])
    posed = mesh.copy()
    posed.positions = hb._wave(np.array(mesh.positions), 2, rest["deformation"])
    style = hairmesh.Style(rest["style"])
    ref = mesh.grow(**rest["grow"])
    ref.resynthesize(posed)
    ref.apply_style(posed, style)
    got = hairmesh.Strands.load(tmp_path / "r2.hair")
    np.testing.assert_array_equal(got.points, ref.points)
    ref_moving = posed.grow(style=style, **rest["grow"])
    np.testing.assert_array_equal(hairmesh.Strands.load(tmp_path / "m2.hair").points,
                                  ref_moving.points)
    shot["frames"] = [3, 4]
    path.write_text(json.dumps(shot))
    # The command line with a LocalCluster of its own (the serial path is the fixture's).
    r = subprocess.run([sys.executable, "-m", "hairmesh.batch", str(path), "--scheduler",
                        "local", "--workers", "1"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "2 frames in" in r.stdout
    assert sorted(os.listdir(tmp_path / "cli")) == ["frame_0003.hair", "frame_0004.hair"]
    assert (tmp_path / "cli" / "frame_0003.hair").read_bytes() == serial["frame_0003.hair"]
    path.write_text("{ not json")
    r = subprocess.run([sys.executable, "-m", "hairmesh.batch", str(path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "cli.json:1:" in r.stderr
