"""Layer 5: the controller diagram, one run loop with its sim and hardware drivers, campaigns."""
