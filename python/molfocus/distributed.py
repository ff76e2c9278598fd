"""Movies rendered on a Dask cluster: ``Scene.record(..., client=client)``.

The movie is cut into as many frame ranges (shards) as the cluster has workers; each worker
renders its shard as ``molfocus record --shard K/N`` renders one, with a renderer of its own,
and sends back the PNG frames and the shard's manifest; the caller checks them and writes the
movie as ``molfocus join`` does. The frames are the ones ``record`` writes on one machine and
the movie is encoded from them by the same encoder settings, so it is the same movie. A worker
that dies has its shard rendered again by another (Dask reschedules it); progress comes back
from the workers frame by frame.
"""

from __future__ import annotations

import os
import tempfile
import time
import uuid
from typing import Any

from . import _molfocus


def _without_output(argv: list) -> list:
    """``record``'s arguments less ``--output X``: each shard names its own folder."""
    out, skip = [], False
    for arg in argv:
        if skip:
            skip = False
        elif arg == "--output":
            skip = True
        else:
            out.append(arg)
    return out


def _render_shard(spec: dict, source: str, argv: list, shard: int, shards: int, queue: str) -> dict:
    """On a worker: the scene rebuilt, shard ``shard`` of ``shards`` rendered into a folder of its
    own; returns its files (frames and manifest) by name."""
    from distributed import Queue

    from . import Scene

    scene = Scene._from_spec(spec)
    progress = Queue(queue)

    def report(done: int, total: int) -> None:
        progress.put((shard, done))

    with tempfile.TemporaryDirectory(prefix=f"molfocus-shard-{shard}-of-{shards}-") as folder:
        scene._native.record(source, argv + ["--output", folder, "--shard", f"{shard}/{shards}"], report)
        files = {}
        for name in os.listdir(folder):
            with open(os.path.join(folder, name), "rb") as f:
                files[name] = f.read()
    return files


def record(scene: Any, client: Any, source: str, argv: list, output: str, progress: bool) -> None:
    """Records the movie ``argv`` describes on ``client``'s workers into ``output``."""
    from distributed import Queue

    from . import progress_bar

    total = scene._native.frame_count(source, argv)
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    shards = max(1, min(total, workers))
    name = f"molfocus-{uuid.uuid4().hex}"
    queue = Queue(name, client=client)
    spec, base = scene._spec(), _without_output(argv)
    futures = {
        client.submit(_render_shard, spec, source, base, k, shards, name, key=f"{name}-shard-{k}-of-{shards}", pure=False): k
        for k in range(1, shards + 1)
    }
    # Frames done of each shard: the most any try of it reported (a try on a worker that died
    # starts again from zero), all its frames once it is back.
    done = {k: 0 for k in futures.values()}
    try:
        with progress_bar(progress, output) as report, tempfile.TemporaryDirectory(prefix="molfocus-parts-") as parts:
            pending = dict(futures)
            while pending:
                for shard, count in queue.get(batch=True):
                    done[shard] = max(done[shard], count)
                for future in [f for f in pending if f.done()]:
                    shard, files = pending.pop(future), future.result()
                    for file, data in files.items():
                        with open(os.path.join(parts, file), "wb") as f:
                            f.write(data)
                    done[shard] = sum(1 for file in files if file.endswith(".png"))
                if report is not None:
                    report(sum(done.values()), total)
                if pending:
                    time.sleep(0.1)
            _molfocus.join(parts, output)
    except BaseException:
        client.cancel(list(futures))
        raise
