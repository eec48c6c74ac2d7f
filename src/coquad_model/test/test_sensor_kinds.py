"""The sensor-kind registry is the one source of a kind's facts: every profile's kinds are
registered, each kind's names are its own, and the figures the estimator shares are the sim's
own parameters (the same specs)."""

import re

import pytest

from coquad_model.sensing import PROFILE_KINDS
from coquad_model.sensor_figures import FIGURES, figure
from coquad_model.sensor_kinds import CHANNELS, KINDS


def test_every_profile_kind_is_registered_and_every_kind_sampled_by_a_profile():
    used = {k for kinds in PROFILE_KINDS.values() for k in kinds}
    assert used <= set(KINDS)
    assert set(KINDS) <= used, "a registered kind no profile samples"


@pytest.mark.parametrize("name", sorted(KINDS))
def test_a_kind_names_only_its_own_parameters(name):
    k = KINDS[name]
    assert k.name == name and k.channels[0].name == name
    names = [s.name for s in k.parameters]
    assert len(set(names)) == len(names)
    assert all(n.startswith(name + ".") for n in names + [s.name for s in k.figures])
    # the shared figures are among the sim's parameters, the very same specs
    assert all(any(s is p for p in k.parameters) for s in k.figures)
    assert set(k.message_fields) <= set(names)


def test_channels_and_topics_are_unique_and_types_are_message_names():
    channels = [ch for k in KINDS.values() for ch in k.channels]
    assert len(CHANNELS) == len(channels)
    assert len({ch.path for ch in channels}) == len(channels)
    for ch in channels:
        assert re.fullmatch(r"[a-z_]+(/[a-z_]+)*", ch.path), ch.name
        assert re.fullmatch(r"[a-z_]+/msg/[A-Z][A-Za-z]+", ch.type_name), ch.name


def test_the_shared_figures_are_the_kinds():
    assert list(FIGURES) == [s.name for k in KINDS.values() for s in k.figures]
    assert figure("imu.gyro_bias_std_rad_s") is KINDS["imu"].figures[1]
    with pytest.raises(KeyError):
        figure("mocap.rate_hz")           # the sim's own, not shared
