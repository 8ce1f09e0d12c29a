"""Runs the unittest modules beside this file and prints TAP (one line per
test method), so that automake's TAP driver counts every Python test."""
import os
import sys
import unittest


class TapResult(unittest.TextTestResult):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.n = 0

    def _line(self, ok, test, note=""):
        self.n += 1
        print("%s %d - %s%s" % ("ok" if ok else "not ok", self.n, test.id(), note), flush=True)

    def _details(self, err, test):
        for line in self._exc_info_to_string(err, test).splitlines():
            print("# " + line)

    @staticmethod
    def _cpu():
        t = os.times()  # this process and the examples it ran
        return t.user + t.system + t.children_user + t.children_system

    def startTest(self, test):
        self._t0 = self._cpu()
        super().startTest(test)

    def addSuccess(self, test):
        super().addSuccess(test)
        self._line(True, test, " (%.2f s CPU)" % (self._cpu() - self._t0))

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._line(False, test)
        self._details(err, test)

    def addError(self, test, err):
        super().addError(test, err)
        self._line(False, test)
        self._details(err, test)

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._line(True, test, " # SKIP " + reason)

    def addExpectedFailure(self, test, err):
        super().addExpectedFailure(test, err)
        self._line(True, test, " # TODO expected failure")

    def addUnexpectedSuccess(self, test):
        super().addUnexpectedSuccess(test)
        self._line(False, test, " (unexpected success)")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    suite = unittest.defaultTestLoader.discover(here, pattern="test_*.py", top_level_dir=here)
    print("1..%d" % suite.countTestCases(), flush=True)
    runner = unittest.TextTestRunner(stream=open(os.devnull, "w"), resultclass=TapResult)
    runner.run(suite)
    # failures are in the TAP lines; a crash shows as a short plan and a bad status
    return 0


if __name__ == "__main__":
    sys.exit(main())
