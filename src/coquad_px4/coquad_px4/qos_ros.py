"""The QoS PX4's uXRCE-DDS bridge uses, and what coquad_px4 uses to match it.

PX4 v1.15 (``src/modules/uxrce_dds_client``, PX4 user guide "ROS 2 User Guide", QoS
section): the client's *readers* (``fmu/in/*``) are best effort; its *writers*
(``fmu/out/*``) are best effort, transient local. A reliable ROS 2 subscriber never matches
a best-effort writer, hence:

* ``TO_PX4`` for our writers to ``fmu/in/*``: best effort (what the reader takes anyway),
  volatile, keep last 1: a setpoint that is late is dropped, never queued and replayed.
* ``FROM_PX4`` for our readers of ``fmu/out/*``: best effort, transient local, keep last 1
  (the profile of PX4's ROS 2 examples): the newest status even if it was written before
  we joined.

The PX4 stand-in (``coquad_testing.px4_standin``) uses them the other way round, as PX4 does.
"""

from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

from coquad_ros.qos import keep_last

TO_PX4 = keep_last(1, ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.VOLATILE)

FROM_PX4 = keep_last(1, ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.TRANSIENT_LOCAL)

#: PX4's own side: its readers (fmu/in) and writers (fmu/out).
PX4_READER = TO_PX4
PX4_WRITER = FROM_PX4
