"""drake-lfd: learning from demonstration for scooping with a Franka Panda, in Drake."""

__version__ = "0.1.0"
