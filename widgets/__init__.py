"""Qt views and controls bound to state/. Nothing here computes mathematics."""
