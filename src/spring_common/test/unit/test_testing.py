"""wait_for returns the condition's value, and its timeout names what it waited for."""

import pytest
from spring_common.testing import ConditionTimeout, wait_for


def test_returns_first_truthy_value():
    values = iter([0, None, 7])
    assert wait_for(lambda: next(values), 1.0, "a value", period_s=0.001) == 7


def test_timeout_names_the_condition_and_last_error():
    def broken():
        raise KeyError("p9")

    with pytest.raises(ConditionTimeout, match="person p9 tracked.*KeyError"):
        wait_for(broken, 0.05, "person p9 tracked", period_s=0.01)
