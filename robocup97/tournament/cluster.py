"""A Dask cluster as the tournament's workers: the scheduler's address, the connection, the matches.

Every match runs as :func:`~robocup97.tournament.task.play_task_supervised` on a Dask
worker, so the worker supervises a match process of its own (a hanging or crashing team
never takes the worker down, and the next run on the cluster finds it healthy). What
can go wrong with the cluster itself is said in one line: an address that is not one, a
scheduler that does not answer (or is not a Dask scheduler) within ``--scheduler-timeout``,
and a cluster left without workers for that long mid-run.
"""

from __future__ import annotations

import re
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from robocup97.errors import describe
from robocup97.tournament.task import MatchTask, play_task_supervised

#: ``[scheme://]host[:port]`` as Dask takes it (``tcp://10.0.0.5:8786``, ``localhost:8786``).
_ADDRESS = re.compile(r"((tcp|tls|ws|wss|ucx|inproc)://)?[^\s:/]+(:\d{1,5})?(/\S*)?")
#: How often a waiting run asks whether the cluster still has workers (s).
_WORKERS_POLL_S = 1.0


class SchedulerError(ConnectionError):
    """The Dask scheduler could not be reached (nothing was played or written)."""


class NotPlayed(Exception):
    """Raised after the last finished record: some matches could not be played (the message
    says why); the run turns it into :class:`~robocup97.tournament.runner.RunStopped`."""


def check_address(scheduler: Any) -> None:
    """A ``ValueError`` for a scheduler that is neither a ``distributed.Client`` nor an address."""
    if scheduler is None or type(scheduler).__name__ == "Client":
        return
    if not isinstance(scheduler, str) or not _ADDRESS.fullmatch(scheduler):
        raise ValueError(
            f"--scheduler {scheduler!r}: not a Dask scheduler address; expected [tcp://]HOST:PORT "
            "(e.g. tcp://10.0.0.5:8786)"
        )


def connect(scheduler: Any, timeout: float) -> Any:
    """A ``distributed.Client`` of ``scheduler`` (an address or a client); :class:`SchedulerError` if
    it does not answer as a Dask scheduler within ``timeout`` seconds.

    The connection is made in a thread of its own: Dask's own timeout covers opening the
    connection, not a service on that port that accepts it and never answers.
    """
    from distributed import Client

    if isinstance(scheduler, Client):
        return scheduler
    got: dict[str, Any] = {}

    def attempt() -> None:
        try:
            got["client"] = Client(scheduler, timeout=timeout, set_as_default=False)
        except Exception as exc:
            got["error"] = exc

    thread = threading.Thread(target=attempt, name="robocup97-connect", daemon=True)
    thread.start()
    thread.join(timeout + 2.0)
    if "client" in got:
        return got["client"]
    why = describe(got["error"]) if "error" in got else "no answer: is it a Dask scheduler?"
    raise SchedulerError(
        f"could not reach the Dask scheduler {scheduler!r} within {timeout:g} s ({why}); check the "
        "address and that the scheduler runs (dask scheduler), or play without --scheduler"
    )


def execute_dask(
    tasks: Sequence[MatchTask], play: Callable[[MatchTask], Any] | None, client: Any, timeout: float
) -> Iterable[dict[str, Any]]:
    """Records of ``tasks`` as the cluster finishes them; :class:`NotPlayed` after the last one if
    some failed, or at once if the cluster has had no worker for ``timeout`` seconds."""
    from distributed import as_completed

    futures = client.map(play_task_supervised, list(tasks), play=play, pure=False)
    task_of = {fut.key: task for fut, task in zip(futures, tasks)}
    failed: list[tuple[MatchTask, BaseException]] = []
    done = as_completed(futures, loop=client.loop)
    workerless_since: float | None = None
    asked = 0.0
    try:
        while not done.is_empty():
            if not done.has_ready():
                now = time.monotonic()
                if now - asked >= _WORKERS_POLL_S:
                    asked = now
                    if client.nthreads():
                        workerless_since = None
                    elif workerless_since is None:
                        workerless_since = now
                    elif now - workerless_since > timeout:
                        raise NotPlayed(
                            f"the Dask cluster has had no workers for {timeout:g} s (--scheduler-timeout); "
                            f"{done.count()} match(es) were waiting"
                        )
                time.sleep(0.05)
                continue
            for fut in done.next_batch(block=False):
                try:
                    rec = fut.result()
                except Exception as exc:  # a task that killed its workers (KilledWorker), a lost cluster
                    failed.append((task_of[fut.key], exc))
                    continue
                yield rec
    finally:
        client.cancel(futures)
    if failed:
        task, exc = failed[0]
        raise NotPlayed(
            f"{len(failed)} match(es) failed on the Dask cluster, first fixture {task.fixture} "
            f"replay {task.replay} ({describe(exc)})"
        ) from exc
