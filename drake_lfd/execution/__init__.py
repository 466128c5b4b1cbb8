"""Layer 1: the skill's pure run-time rules (sequencer, supervision, wrench features, pose command)."""
