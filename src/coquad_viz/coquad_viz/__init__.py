"""coquad_viz: the live view of the graph on a Foxglove WebSocket server."""
