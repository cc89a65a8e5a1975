"""The map axes from the command line: ranges and lists, and bad ones refused."""

from __future__ import annotations

import pytest

from drake_launch.stability.maps import parse_range


def test_ranges_and_lists():
    assert parse_range("4:6:0.5") == [4.0, 4.5, 5.0, 5.5, 6.0]
    assert parse_range("1,2,5") == [1.0, 2.0, 5.0]


@pytest.mark.parametrize("text", ["4:10:0", "10:4:0.5", "4:10:-1", "4:10", "4:x:1"])
def test_bad_ranges_are_value_errors(text):
    with pytest.raises(ValueError):
        parse_range(text)
