import pytest

from fuzzywing.study import StudyOptions, StudyOptionsError


def test_bad_options_are_named():
    with pytest.raises(StudyOptionsError, match="method='newton'"):
        StudyOptions(method="newton")
    with pytest.raises(StudyOptionsError, match=r"alpha=1.5 must lie in \[0, 1\]"):
        StudyOptions(alpha=1.5)
    with pytest.raises(StudyOptionsError, match="unknown study option"):
        StudyOptions().replace(alfa=0.5)
    assert StudyOptions().replace(alpha=0.5).alpha == 0.5
