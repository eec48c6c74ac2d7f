"""Central Tracking-LQR and PD controllers and the eq. 17 allocator."""
