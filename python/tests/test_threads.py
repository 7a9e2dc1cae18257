# SPDX-License-Identifier: Apache-2.0
"""Long operations release the GIL; a second thread touching a busy object gets an error."""

import threading
import time

import pytest

import hairmesh


def test_grow_releases_the_gil(short_cut):
    for _ in range(3):
        short_cut.extrude_all(distance=0.5)
    hairmesh.set_max_threads(1)  # leave a core for this thread
    try:
        count = 50_000
        while True:  # a call long enough to measure, whatever the machine
            start = time.perf_counter()
            short_cut.grow(count=count, seed=1)
            alone = time.perf_counter() - start
            if alone > 0.2 or count >= 3_200_000:
                break
            count *= 2
        ticks = []
        worker = threading.Thread(target=lambda: short_cut.grow(count=count, seed=1))
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
        worker.join()
    finally:
        hairmesh.set_max_threads(0)
    gaps = [b - a for a, b in zip(ticks, ticks[1:])]
    # With the GIL held for the whole call this thread would stall for about `alone` seconds.
    assert len(ticks) > 100 and max(gaps) < 0.5 * alone, (alone, max(gaps), len(ticks))


def test_busy_object_refuses_a_second_thread(short_cut):
    inside = threading.Event()
    release = threading.Event()
    errors = []

    def blocking_progress(fraction):
        inside.set()
        release.wait(10)
        return True

    def run():
        try:
            short_cut.grow(count=5000, seed=1, progress=blocking_progress)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    worker = threading.Thread(target=run)
    worker.start()
    try:
        assert inside.wait(10)
        # grow only reads the mesh: reading is fine, changing it is refused.
        assert short_cut.vertex_count > 0 and short_cut.validate() == []
        before = short_cut.hash()
        with pytest.raises(RuntimeError, match="another thread"):
            short_cut.extrude_all(distance=1.0)
        assert short_cut.hash() == before
    finally:
        release.set()
        worker.join()
    assert not errors
    short_cut.extrude_all(distance=1.0)  # free again


def test_progress_callback_may_come_from_worker_threads(short_cut):
    calls = []
    short_cut.grow(count=30000, seed=2, progress=lambda f: calls.append(threading.get_ident()) is None)
    assert calls


def test_ctrl_c_cancels_and_changes_nothing(short_cut):
    import _thread

    import numpy as np

    strands = short_cut.grow(count=20000, seed=1)
    before = strands.points.copy()
    short_cut.positions[:] += 1.0
    calls = []

    def interrupt(fraction):
        if not calls:
            _thread.interrupt_main()  # what Ctrl-C does
        calls.append(fraction)
        return True

    with pytest.raises(KeyboardInterrupt):
        strands.resynthesize(short_cut, progress=interrupt)
    np.testing.assert_array_equal(strands.points, before)
