import pytest

import fuzzywing


@pytest.fixture(scope="session")
def example1():
    return fuzzywing.load_problem("example1")
