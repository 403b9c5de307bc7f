"""Benchmarks: scripts that print figures (``python -m benchmarks.step``). Not tests."""
