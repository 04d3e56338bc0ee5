"""Human-aware navigation: social cost maps, approach poses, global path, social MPC and the
Navigate action server."""
