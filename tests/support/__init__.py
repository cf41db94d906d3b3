"""Helpers shared by the tests: geometry, hypothesis strategies, fuzzing, paths."""
