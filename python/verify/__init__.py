"""Recompute EXPERIMENTS.md's summary from the simulator's logs alone (see ``__main__``)."""
