"""Behaviour manager: Petri-net plan executor, social and dialogue state, monitoring web page."""
