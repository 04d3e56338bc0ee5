"""Reinforcement-learning navigation controller (an alternative to the social MPC).

Importing the package registers the environment ``SpringSocialNav-v0`` (`rl_nav.env`) with
gymnasium; the entry point is a string, so nothing heavy is imported until it is made.
"""

import gymnasium

ENV_ID = "SpringSocialNav-v0"
if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="rl_nav.env:SocialNavEnv")
