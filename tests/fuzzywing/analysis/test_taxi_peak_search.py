"""The taxi case's bounded maximum-stress search over candidate states, against the plain
maximum over every candidate."""

from __future__ import annotations

import numpy as np

from fuzzywing.analysis.taxiing.peaks import MAX_WIDTH, Candidates


def test_every_candidate_above_the_best_is_evaluated():
    # three times MAX_WIDTH candidates of one sample, all with a loose bound (every one may be
    # the peak), the largest stress far down the list: the search reaches it
    rng = np.random.default_rng(3)
    m = 3 * MAX_WIDTH
    q = rng.uniform(-1.0, 1.0, (m, 1))
    q[int(2.5 * MAX_WIDTH)] = 7.0
    cands = Candidates(1, 1)
    cands.add(np.zeros(m, dtype=int), q, np.full(m, 100.0))
    calls = []

    def stress(block):
        calls.append(block.shape[2])
        return np.abs(2.0 * block[:, 0, :])

    peak = cands.peak(stress, np.zeros(1))
    assert peak[0] == 14.0  # |2 q| at the largest q
    assert sum(calls) >= m and max(calls) <= MAX_WIDTH


def test_the_search_stops_at_a_bound_below_the_best():
    # two samples: the first one's exact lower value already exceeds every bound (nothing to
    # evaluate), the second's candidates ranked by bound, the peak in the first block
    cands = Candidates(2, 1)
    q = np.array([[5.0], [1.0], [2.0], [3.0]])
    cands.add(np.array([0, 1, 1, 1]), q, np.array([4.0, 2.5, 2.1, 3.5]))
    seen = []

    def stress(block):
        seen.append(block.copy())
        return np.abs(block[:, 0, :])

    peak = cands.peak(stress, np.array([4.5, 0.0]))
    np.testing.assert_array_equal(peak, [4.5, 3.0])
    assert len(seen) == 1  # one block: after it the next bound (none left) cannot beat 3
    np.testing.assert_array_equal(seen[0][0], 0.0)  # sample 0's columns are zero states
    # dropping a sample's candidates leaves its lower value
    cands.drop(np.array([False, True]))
    np.testing.assert_array_equal(cands.peak(stress, np.array([4.5, 0.5])), [4.5, 0.5])
    assert Candidates(1, 1).peak(stress, np.array([2.0]))[0] == 2.0
