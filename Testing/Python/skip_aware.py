"""Running a test file so that ctest tells a skipped test from a passed one.

unittest exits 0 when its tests were skipped; ctest would report that as Passed. main() exits
1 when a test failed, else 77 (the SKIP_RETURN_CODE the project's CMake sets on Python tests)
when anything was skipped (a test, a subtest, a whole class from its setUpClass), naming each
on stderr, so that a file that could not run whole is reported Skipped, never Passed; else 0.
"""

import sys
import unittest

SKIP_RETURN_CODE = 77


def main(**arguments):
    program = unittest.main(exit=False, **arguments)
    result = program.result
    if not result.wasSuccessful():
        sys.exit(1)
    if result.skipped:
        for test, reason in result.skipped:
            print("skipped: %s: %s" % (test, reason), file=sys.stderr)
        sys.exit(SKIP_RETURN_CODE)
    sys.exit(0)
