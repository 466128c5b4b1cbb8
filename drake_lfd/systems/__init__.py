"""Layer 3: Drake LeafSystems, each a thin adapter over one pure core."""
