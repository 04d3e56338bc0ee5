"""Behaviour manager: Petri-net plan executor, social and dialogue state, and the monitoring web page."""
