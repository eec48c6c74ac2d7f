"""The launcher's CPU latency request (``--cpu-latency US``), held for the whole flight.

Linux's PM QoS interface (kernel Documentation/power/pm_qos_interface.rst): a process that
opens ``/dev/cpu_dma_latency`` and writes a signed 32-bit latency in microseconds keeps every
CPU out of idle states that take longer to leave, for as long as the file stays open;
closing it (or exiting) drops the request. 0 keeps idle CPUs polling instead of halting: in a
virtual machine a halted vCPU is woken through the hypervisor, and a real-time chain that
idles between periods pays that on every hop (docs/decisions/0007-cpu-placement.md). It is the
request cyclictest makes by default. The price is CPU time: idle CPUs spin.
"""

from __future__ import annotations

import os
import struct

DEVICE = "/dev/cpu_dma_latency"


def check_allowed(device: str = DEVICE) -> str | None:
    """Why the request cannot be made here, in one line (None: it can)."""
    if not os.path.exists(device):
        return f"{device} does not exist (a kernel without PM QoS)"
    if not os.access(device, os.W_OK):
        return f"{device} is not writable: needs root"
    return None


class CpuLatency:
    """The request, held from ``hold()`` to ``release()`` (or ``with CpuLatency(0): ...``).
    ``us`` None: no request."""

    def __init__(self, us: int | None, device: str = DEVICE) -> None:
        if us is not None and not (isinstance(us, int) and us >= 0):
            raise ValueError(f"cpu latency: must be an integer >= 0 us, got {us!r}")
        self.us, self.device = us, device
        self._fd: int | None = None

    @property
    def held(self) -> bool:
        """The request is held: the device file is open."""
        return self._fd is not None

    def hold(self) -> None:
        """Make the request (OSError, with the device's reason, if the kernel refuses)."""
        if self.us is not None and self._fd is None:
            fd = os.open(self.device, os.O_WRONLY)
            try:
                os.write(fd, struct.pack("i", self.us))
            except OSError:
                os.close(fd)
                raise
            self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> CpuLatency:
        self.hold()
        return self

    def __exit__(self, *_exc) -> None:
        self.release()
