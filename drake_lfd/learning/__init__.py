"""Layer 1: GMM/BIC/GMR and the GMM-emission HMM, pure numpy/scipy (no Drake import)."""
