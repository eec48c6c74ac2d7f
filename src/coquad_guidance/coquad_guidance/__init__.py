"""Paparazzi reference generators, reference PD and missions."""
