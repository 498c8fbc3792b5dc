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


def test_batch_shared_parameters_are_not_sampled(example1):
    # one runway and one taxi time grid serve a whole batch: --uncertain all once failed
    # inside the study ("bump_height must be the same for every sample of a batch")
    from fuzzywing.exceptions import FuzzyWingError
    from fuzzywing.study.model import uncertain_parameters

    keys = uncertain_parameters(example1, "all")
    assert keys and not any(k.startswith("options.runway.") or k == "taxi.time_step"
                            for k in keys)
    assert "material.youngs_modulus" in keys
    with pytest.raises(FuzzyWingError, match="cannot vary between the samples"):
        uncertain_parameters(example1, ("options.runway.bump_height",))
