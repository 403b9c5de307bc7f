"""The network editor overlay (paper 3, Figures 1 and 5): rewire a vehicle while it runs."""
