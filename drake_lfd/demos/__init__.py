"""Demonstrations: scripted motions and the simulated kinesthetic teacher."""
