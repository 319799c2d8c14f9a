"""Running a test file so that ctest tells a skipped test from a passed one.

unittest exits 0 when its tests were skipped; ctest would report that as Passed. main() exits
77 (the SKIP_RETURN_CODE the project's CMake sets on Python tests) when every test of the file
was skipped, 1 when one failed, else 0. Subtests skipped inside a test that ran do not make the
file skipped.
"""

import sys
import unittest

SKIP_RETURN_CODE = 77


def main(**arguments):
    program = unittest.main(exit=False, **arguments)
    result = program.result
    if not result.wasSuccessful():
        sys.exit(1)
    whole_tests_skipped = [test for test, _ in result.skipped
                           if not isinstance(test, unittest.case._SubTest)]
    if result.testsRun and len(whole_tests_skipped) == result.testsRun:
        print("every test was skipped", file=sys.stderr)
        sys.exit(SKIP_RETURN_CODE)
    sys.exit(0)
