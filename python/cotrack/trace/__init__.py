"""Readers of the kernel's traces of a cotrack run (scripts/trace-jitter)."""
