"""Support code for the tests: plain modules, no test functions."""
