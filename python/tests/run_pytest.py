"""Runs the Python test suite for ctest: exit 77 (skipped) when NumPy or pytest is missing, and
a failure when pytest collects no tests (its exit code 5)."""

import sys

try:
    import numpy  # noqa: F401
    import pytest
except ImportError as e:
    print(f"python_tests skipped: {e} (Debian: python3-numpy python3-pytest)")
    sys.exit(77)

code = pytest.main(sys.argv[1:])
if code == pytest.ExitCode.NO_TESTS_COLLECTED:
    print("python_tests: no tests collected")
    sys.exit(1)
sys.exit(int(code))
