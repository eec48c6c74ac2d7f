"""Offline tools for coquad flight records: read ``run.mcap``, compute metrics, draw figures.

``recording`` reads an MCAP file into numpy arrays (mcap + mcap_ros2, no ROS installation
needed), ``metrics`` is pure numpy (no ROS, no matplotlib), ``figures`` draws PNGs with
matplotlib's Agg backend, ``report`` ties them together for ``scripts/coquad_report.py``.
"""
