"""coquad_estimation: the state estimator of the coquad graph: an error-state Kalman
filter fusing every agent's sensors into coquad/state (pure core, thin estimator node)."""
