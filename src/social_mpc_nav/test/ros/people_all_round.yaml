# Loaded over ari_fake_robot/config/people.yaml for nav_people.test: the head camera sees the
# whole hall all round, so that the test measures its distance to every person at every moment
# from TF.
perception:
  range_max_m: 15.0               # the whole hall (m)
  fov_rad: 6.283185307            # all around (rad)
