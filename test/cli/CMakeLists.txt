# The command-line tests are pytest suites (test_*.py), run outside CTest:
#   EHCTL_BIN=<build>/src/ehctl python3 -m pytest test/cli
# Nothing to build here.
