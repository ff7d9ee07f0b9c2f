"""Peer codes that floatline's benchmarks compare against.

Optional: ``pip install -e ".[peers]"``.
"""
