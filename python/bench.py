"""The Python package's speed against the command line's, in one process and one run.

    python python/bench.py [--frames N]
    python python/bench.py --dask [--runs R]

Rows, each the median of N renders at 640x360 (no antialiasing), with its ratio to the
command line's frame (a renderer made as `molfocus render` makes its one, timed before and
after in the same process):

- a second render of an unchanged scene (no upload);
- new positions of all 47,681 atoms of adk_oplsaa (the next XTC frame, read by MDAnalysis),
  then a render.

Targets: the first at most 1.0x, the second at most 1.2x.

With --dask: a 60-frame turntable movie (MP4, 640x360, coverage depth of field) recorded alone
and on a two-worker dask LocalCluster (one thread each), interleaved R times, with the median
ratio: what splitting a movie costs where the workers share the machine's cores. The figures go
into docs/benchmarks.md.
"""

import argparse
import pathlib
import statistics
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
# The installed package, not its sources beside this file (which lack the built extension).
sys.path = [p for p in sys.path if pathlib.Path(p or ".").resolve() != HERE]
import molfocus as mf  # noqa: E402

DATA = HERE.parent / "tests" / "data"


def median_ms(times):
    return 1000.0 * statistics.median(times)


def dask_movie(runs):
    import tempfile

    from distributed import Client, LocalCluster

    movie = dict(turntable=90, seconds=2, fps=30, width=640, height=360, dof="coverage", progress=False)
    scene = mf.Scene(DATA / "adk_open.pdb").lens(focus="resid 141", f_number=2.8)
    alone, cluster = [], []
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as local, Client(local) as client, \
            tempfile.TemporaryDirectory() as out:
        # Each side once untimed: pipelines compile, workers import molfocus.
        scene.record(f"{out}/warm.mp4", **movie)
        scene.record(f"{out}/warm.mp4", client=client, **movie)
        for _ in range(runs):
            for times, extra in [(alone, {}), (cluster, {"client": client})]:
                start = time.perf_counter()
                scene.record(f"{out}/movie.mp4", **movie, **extra)
                times.append(time.perf_counter() - start)
    ratios = sorted(c / a for a, c in zip(alone, cluster))
    print(f"60 frames, 640x360, coverage; {runs} interleaved runs each")
    print(f"{'recorded':<36} {'median s':>9}")
    print(f"{'alone':<36} {statistics.median(alone):>9.2f}")
    print(f"{'on a LocalCluster of 2 workers':<36} {statistics.median(cluster):>9.2f}")
    print(f"ratio, cluster to alone: median {statistics.median(ratios):.2f} (range {ratios[0]:.2f}-{ratios[-1]:.2f})")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--dask", action="store_true")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    if args.dask:
        dask_movie(args.runs)
        return
    import MDAnalysis as mda

    gro, xtc = DATA / "adk_oplsaa.gro", DATA / "adk_oplsaa.xtc"
    universe = mda.Universe(str(gro), str(xtc))
    frames = [ts.positions.copy() for ts in universe.trajectory]
    scene = mf.Scene(gro)
    size = dict(width=640, height=360)
    options = ["--width", "640", "--height", "360", "--supersample", "1"]
    scene.render(**size, supersample=1)  # compiles the pipelines

    # The command line's renderer before and after the script's renders, so that drift on the
    # machine hits both alike.
    half = max(args.frames // 2, 1)
    command_line = scene._native.command_line_frame_times(options, half)
    unchanged, moved = [], []
    for k in range(args.frames):
        start = time.perf_counter()
        scene.render(**size, supersample=1)
        unchanged.append(time.perf_counter() - start)
        start = time.perf_counter()
        scene.positions = frames[k % len(frames)]
        scene.render(**size, supersample=1)
        moved.append(time.perf_counter() - start)
    command_line += scene._native.command_line_frame_times(options, half)
    base = median_ms(command_line)
    print(f"{universe.atoms.n_atoms} atoms, 640x360, median of {args.frames} renders each")
    print(f"{'what':<44} {'ms':>8} {'x command line':>15}")
    print(f"{'command line frame (molfocus render)':<44} {base:>8.1f} {1.0:>15.2f}")
    for name, times in [("second render of an unchanged scene", unchanged),
                        ("positions of all atoms, then render", moved)]:
        print(f"{name:<44} {median_ms(times):>8.1f} {median_ms(times) / base:>15.2f}")


if __name__ == "__main__":
    main()
