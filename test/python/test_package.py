"""The package's surface: every public name is typed in the stubs and documented."""

import os
import re

import proxima

STUBS = os.path.join(os.path.dirname(proxima.__file__), "__init__.pyi")


def test_every_public_name_is_in_the_type_stubs():
    stubs = open(STUBS).read()
    declared = set(re.findall(r"^(?:class|def) (\w+)", stubs, re.MULTILINE))
    missing = [n for n in proxima.__all__ if n not in declared]
    assert not missing, f"not in __init__.pyi: {missing}"


def test_every_public_name_is_documented():
    undocumented = [n for n in proxima.__all__ if not (getattr(proxima, n).__doc__ or "").strip()]
    assert not undocumented, undocumented


def test_the_extension_is_the_one_beside_the_package():
    assert os.path.dirname(proxima._proxima.__file__) == os.path.dirname(proxima.__file__)
