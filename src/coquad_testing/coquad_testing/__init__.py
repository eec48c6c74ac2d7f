"""coquad_testing: run and check coquad graphs from tests, yours included.

``graph_run`` and ``launch_watch`` run the launcher on a test's own domain and watch it with
bounded waits; ``in_process`` flies the same launcher arguments in-process (no graph), for
tests of the laws, the estimator, the wind or a mission; ``standins`` are a plant and a
controller written from the contract only (what a hardware driver must do); ``px4_standin``
plays PX4 for the bridges; ``contract`` reads the contract document's tables; ``netns`` makes
network namespaces for two-host tests.
"""
