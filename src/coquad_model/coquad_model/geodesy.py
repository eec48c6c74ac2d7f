"""Geodesy and the standard atmosphere: the conversions a GNSS receiver's fix and a barometer's
pressure need, written once for the sensors that make them and the estimator that reads them.

- Local tangent plane on a sphere of radius ``EARTH_RADIUS_M`` (small-distance approximation:
  errors about 1e-7 relative over the kilometres of a mission).
- ISA troposphere ``P = P0 (1 - 2.25577e-5 h)^5.25588`` (ICAO Doc 7488, Manual of the ICAO
  Standard Atmosphere), ``h`` the altitude above the reference where ``P = P0``.
"""

from __future__ import annotations

import math

#: ISA troposphere (ICAO Doc 7488): P = P0 (1 - BARO_K h)^BARO_EXP
BARO_K = 2.25577e-5
BARO_EXP = 5.25588
#: [m] mean Earth radius, for the small-distance geodetic conversion
EARTH_RADIUS_M = 6_371_000.0


def pressure_from_altitude(h_m: float, p0_pa: float) -> float:
    """[Pa] ISA troposphere pressure at altitude ``h_m`` above the reference (ICAO Doc 7488)."""
    return p0_pa * (1.0 - BARO_K * h_m) ** BARO_EXP


def altitude_from_pressure(p_pa: float, p0_pa: float) -> float:
    """[m] inverse of ``pressure_from_altitude``."""
    return (1.0 - (p_pa / p0_pa) ** (1.0 / BARO_EXP)) / BARO_K


def ned_to_geodetic(p_ned_m, lat0_deg: float, lon0_deg: float, alt0_m: float
                    ) -> tuple[float, float, float]:
    """(lat [deg], lon [deg], alt [m]) of a local NED point about the origin
    ``(lat0_deg, lon0_deg, alt0_m)``: the local tangent plane on the sphere."""
    n, e, d = (float(v) for v in p_ned_m)
    lat = lat0_deg + math.degrees(n / EARTH_RADIUS_M)
    lon = lon0_deg + math.degrees(e / (EARTH_RADIUS_M * math.cos(math.radians(lat0_deg))))
    return lat, lon, alt0_m - d


def geodetic_to_ned(lat_deg: float, lon_deg: float, alt_m: float, lat0_deg: float,
                    lon0_deg: float, alt0_m: float) -> tuple[float, float, float]:
    """Inverse of ``ned_to_geodetic``: [m] NED of a fix about the origin."""
    n = math.radians(lat_deg - lat0_deg) * EARTH_RADIUS_M
    e = math.radians(lon_deg - lon0_deg) * EARTH_RADIUS_M * math.cos(math.radians(lat0_deg))
    return n, e, alt0_m - alt_m
