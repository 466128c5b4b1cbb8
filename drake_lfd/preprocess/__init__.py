"""Layer 1: preprocessing of demonstrations, pure numpy/scipy (no Drake import)."""
