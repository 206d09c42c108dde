"""The supervised match process: values and errors come back, deaths and hangs name the acting side."""

from __future__ import annotations

import os
import sys
import time

import pytest

from robocup97.match import isolate

from . import calls

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="prctl, signals: Linux")


def test_a_call_returns_its_value_or_raises_its_error_in_one_reused_process():
    pid = isolate.call(os.getpid)
    assert pid != os.getpid() and isolate.call(os.getpid) == pid  # one process, match after match
    assert isolate.call(divmod, 7, 2) == (3, 1)
    with pytest.raises(ArithmeticError, match="no such number"):
        isolate.call(calls.boom)
    isolate.call(os.chdir, "/")  # a call that moves the process...
    assert isolate.call(os.getcwd) == os.getcwd()  # ...is moved back
    assert isolate.call(os.getpid) == pid
    isolate.release()


def test_a_process_that_exits_while_a_side_acts_names_that_side_and_its_status():
    with pytest.raises(isolate.ChildDied) as caught:
        isolate.call(calls.exit_while_acting, 1, 3)
    death = caught.value.death
    assert (death.side, death.doing, death.hung, death.returncode) == ("away", "act()", False, 3)
    assert str(caught.value) == "the match process exited with status 3 while the away team was in act()"
    assert isolate.call(divmod, 1, 1) == (1, 0)  # a new process took its place
    isolate.release()


def test_a_hang_in_c_is_killed_after_its_limit_and_named():
    started = time.monotonic()
    with pytest.raises(isolate.ChildDied) as caught:
        isolate.call(calls.hang_while_acting, 0, 0.2)
    elapsed = time.monotonic() - started
    death = caught.value.death
    assert (death.side, death.hung) == ("home", True)
    assert 0.2 + isolate.GRACE_S <= death.silent_s < elapsed
    assert "stopped answering for" in str(caught.value)


def test_a_death_while_nobody_acts_blames_nobody():
    with pytest.raises(isolate.ChildDied) as caught:
        isolate.call(calls.exit_while_nobody_acts)
    assert caught.value.death.side is None and "outside any team's code" in str(caught.value)
