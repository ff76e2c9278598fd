"""Movies rendered on a Dask cluster (a LocalCluster: no network), and movies and images stopped
by Ctrl-C: the frames are those ``record`` writes alone, and a stopped one leaves nothing."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import molfocus as mf
from conftest import DATA

distributed = pytest.importorskip("distributed")

PDB = DATA / "adk_open.pdb"
DCD = DATA / "adk_dims.dcd"
# 60 frames.
MOVIE = dict(turntable=90, seconds=2, fps=30, width=160, height=90, supersample=1, ao="off")


def cluster():
    return distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)


@pytest.fixture(scope="module")
def client():
    with cluster() as local, distributed.Client(local) as client:
        yield client


def pngs(folder):
    return [(f.name, f.read_bytes()) for f in sorted(folder.glob("*.png"))]


def recorded(scene, folder, **options):
    folder.mkdir()
    scene.record(folder / "%03d.png", **{"progress": False, **MOVIE, **options})
    return pngs(folder)


def test_a_movie_on_a_local_cluster_is_the_movie_recorded_alone(tmp_path, client, capfd):
    scene = mf.Scene(PDB, trajectory=DCD).lens(focus="resid 141", f_number=2.8).style("spheres")
    alone = recorded(scene, tmp_path / "alone")
    assert len(alone) == 60
    assert recorded(scene, tmp_path / "dask", client=client, progress=True) == alone
    # The progress bar counted every frame.
    assert "60/60" in capfd.readouterr().err
    scene.record(tmp_path / "alone.mp4", progress=False, **MOVIE)
    scene.record(tmp_path / "dask.mp4", client=client, progress=False, **MOVIE)
    assert (tmp_path / "dask.mp4").read_bytes() == (tmp_path / "alone.mp4").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["alone", "alone.mp4", "dask", "dask.mp4"]


def test_a_handed_over_scene_travels_to_the_workers(tmp_path, client):
    mda = pytest.importorskip("MDAnalysis")
    scene = mf.Scene.from_mdanalysis(mda.Universe(str(PDB)))
    scene.positions = scene.positions + np.float32(5.0)
    options = dict(seconds=0.4)
    assert recorded(scene, tmp_path / "dask", client=client, **options) == recorded(scene, tmp_path / "alone", **options)


def test_a_killed_worker_costs_its_shard_not_the_movie(tmp_path):
    scene = mf.Scene(PDB)
    alone = recorded(scene, tmp_path / "alone")
    killed = []
    with cluster() as local, distributed.Client(local) as client:
        pids = client.run(os.getpid)

        def kill_a_busy_worker():
            deadline = time.time() + 120
            while time.time() < deadline and not killed:
                busy = [worker for worker, tasks in client.processing().items() if tasks]
                if busy:
                    # Into its shard, not at its start.
                    time.sleep(1.0)
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed.append(busy[0])
                time.sleep(0.05)

        threading.Thread(target=kill_a_busy_worker, daemon=True).start()
        assert recorded(scene, tmp_path / "dask", client=client) == alone
    assert killed


def interrupt_after(seconds):
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_stops_a_movie_and_leaves_nothing_under_its_name(tmp_path):
    scene = mf.Scene(PDB)
    interrupt_after(1.5)
    started = time.time()
    with pytest.raises(KeyboardInterrupt):
        scene.record(tmp_path / "movie.mp4", **{**MOVIE, "seconds": 60})
    assert time.time() - started < 30, "stopped at its next frame, not at the end of 1,800"
    assert list(tmp_path.iterdir()) == []
    # The scene records again afterwards, and Ctrl-C is Python's again.
    scene.record(tmp_path / "again.mp4", progress=False, **{**MOVIE, "seconds": 0.2})
    assert (tmp_path / "again.mp4").stat().st_size > 0
    interrupt_after(0.2)
    with pytest.raises(KeyboardInterrupt):
        time.sleep(5)


def test_ctrl_c_stops_a_reference_image_before_it_is_written(tmp_path, capfd):
    # A new scene's first reference image compiles its pipelines and draws its samples: seconds.
    scene = mf.Scene(PDB).lens(focus="resid 141", f_number=1.4)
    interrupt_after(1.0)
    with pytest.raises(KeyboardInterrupt):
        scene.save(tmp_path / "stopped.png", 320, 180, dof="reference", samples=512, supersample=1)
    assert list(tmp_path.iterdir()) == []
    # Unstopped, its bar counts the samples.
    capfd.readouterr()
    scene.save(tmp_path / "done.png", 320, 180, dof="reference", samples=128, supersample=1)
    assert "128/128" in capfd.readouterr().err
    assert (tmp_path / "done.png").exists()
