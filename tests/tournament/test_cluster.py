"""The Dask cluster's failures, each one line: a bad address, a service that is not Dask, no workers."""

from __future__ import annotations

import socket
import threading
import time

import fakeplay
import pytest

from robocup97.tournament import cluster, run
from robocup97.tournament.runner import RunStopped


@pytest.mark.parametrize("address", ["tcp://", "tcp://host:port", "two words:1", 8786])
def test_a_malformed_address_is_refused_at_once(tmp_path, address, short_schedule):
    started = time.monotonic()
    with pytest.raises(ValueError, match="not a Dask scheduler address; expected"):
        run(short_schedule, scheduler=address, out=tmp_path / "out", play=fakeplay.fake_play)
    assert time.monotonic() - started < 2 and not (tmp_path / "out").exists()


def test_a_service_that_is_not_dask_is_given_up_after_the_timeout(tmp_path, short_schedule):
    silent = socket.socket()  # accepts connections and never says a word
    silent.bind(("127.0.0.1", 0))
    silent.listen()
    address = f"tcp://127.0.0.1:{silent.getsockname()[1]}"
    started = time.monotonic()
    try:
        with pytest.raises(
            cluster.SchedulerError, match=f"could not reach the Dask scheduler '{address}' within 1 s"
        ):
            run(
                short_schedule,
                scheduler=address,
                scheduler_timeout=1,
                out=tmp_path / "out",
                play=fakeplay.fake_play,
            )
    finally:
        silent.close()
    assert time.monotonic() - started < 8
    assert not (tmp_path / "out").exists()


def test_a_cluster_that_loses_its_workers_stops_the_run_and_keeps_what_was_saved(tmp_path, short_schedule):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as local:

        def lose_the_workers():
            while len(list((tmp_path / "records").glob("f*.json"))) < 2:
                time.sleep(0.05)
            local.scale(0)

        threading.Thread(target=lose_the_workers, daemon=True).start()
        started = time.monotonic()
        with pytest.raises(RunStopped, match="the Dask cluster has had no workers for 2 s") as caught:
            run(
                short_schedule,
                replays=4,
                scheduler=local.scheduler_address,
                scheduler_timeout=2,
                out=tmp_path,
                play=fakeplay.slow_fake_play,
            )
    assert time.monotonic() - started < 60
    saved = len(list((tmp_path / "records").glob("f*.json")))
    assert f"{saved} of 20 matches are saved" in str(caught.value) and 2 <= saved < 20
