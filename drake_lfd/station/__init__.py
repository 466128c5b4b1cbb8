"""Layer 4: the plant side: the simulated station and the hardware (LCM) station."""
