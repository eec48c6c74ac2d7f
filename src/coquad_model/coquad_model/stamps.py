"""A ROS time stamp (anything with ``sec`` and ``nanosec``: builtin_interfaces/Time, a
decoded record's) as one number: integer nanoseconds, as every coquad step time is kept, or
seconds. No message import."""

from __future__ import annotations

NS_PER_S = 1_000_000_000


def time_ns(stamp) -> int:
    """[ns] of ``stamp``, exact."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def time_s(stamp) -> float:
    """[s] of ``stamp`` (a float, for time series and progress: exact step arithmetic takes
    ``time_ns``)."""
    return stamp.sec + 1e-9 * stamp.nanosec
