"""The figure-eight mission flown in-process in calm air (coquad_campaign's case: the nodes'
cores as in the lockstep graph, then the launcher's analysis and verdict), both controllers.

The target: within 2 cm RMS of the path (distance of the CG to the nearest point of the
lemniscate, from the time it joined) with TLQR and with PD. Numbers are printed
(``pytest -s``). The flight is read from memory (no run.mcap: what ``read_run`` would read
of it, src/coquad_campaign/test/test_record_rows.py).
"""

import numpy as np
import pytest

from coquad_testing.in_process import fly


@pytest.mark.parametrize("controller", ["tlqr", "pd"])
def test_figure8_is_flown_within_2_cm_of_its_path(controller, tmp_path):
    r = fly(tmp_path / controller, "--scenario", "figure8", "--controller", controller,
            record=False)
    f8 = r.metrics["figure8"]
    print(f"figure8 / {controller}: RMS distance to the path {f8['rms_path_distance_m']:.4f} m"
          f" (max {f8['max_path_distance_m']:.4f} m, horizontal RMS "
          f"{f8['rms_horizontal_distance_m']:.4f} m, altitude RMS "
          f"{f8['rms_altitude_error_m']:.4f} m), joined at {f8['joined_time_s']:.2f} s")
    assert r.verdict["status"] == "flown", r.output
    assert f8["joined"] and f8["rms_path_distance_m"] < 0.02
    # it flew the whole eight, both lobes, end to end (not a hover at the crossing)
    p = r.flight.state["position_ned_m"]
    assert p[:, 0].max() > 19.5 and p[:, 0].min() < -19.5
    assert p[:, 1].max() > 9.5 and p[:, 1].min() < -9.5
    assert np.abs(p[-1000:, 2] + 3.0).max() < 0.05
