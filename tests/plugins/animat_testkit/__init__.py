"""Modules for the backend and interrupt tests (listed as ``plugins: [animat_testkit]``)."""
