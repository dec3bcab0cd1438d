"""The examples in the package's docstrings run and give what they show."""

import doctest

import pitsil


def test_docstring_examples():
    result = doctest.testmod(pitsil, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 40, result
    assert result.failed == 0, result
