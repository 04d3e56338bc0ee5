"""Reinforcement-learning navigation controller (an alternative to the social MPC)."""
