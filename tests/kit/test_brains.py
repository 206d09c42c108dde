"""Brain rows: one record type per layout, shared by every team built alike."""

import numpy as np

from robocup97.kit.brains import BRAIN_FIELDS, Brain, brain_dtype


class _Striker(Brain):
    fields = (("close", np.float64), ("detour", np.int64))


class _Keeper(Brain):
    fields = (("line", np.float64),)


def test_teams_built_alike_share_one_dtype_object_and_others_get_their_own():
    # numba finds a record array's compiled kernel by its dtype: an equal but distinct
    # dtype costs a field-by-field comparison at every call, so the object must be shared.
    first = brain_dtype([_Striker(), _Keeper()])
    again = brain_dtype([_Striker(), _Keeper()])
    assert first is again
    assert np.zeros(5, dtype=first).dtype is first
    other = brain_dtype([_Keeper()])
    assert other is not first
    assert other.names == (*(name for name, *_ in BRAIN_FIELDS), "line")
    assert first.names[-3:] == ("close", "detour", "line")
    assert first.isalignedstruct
