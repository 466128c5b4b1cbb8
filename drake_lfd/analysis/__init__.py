"""Analysis of closed-loop runs: comparison with the demonstrations, and its figures."""
