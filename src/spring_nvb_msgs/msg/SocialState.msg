# The persistent social state, on /interaction_manager/social_state (social_state node, 10 Hz).
std_msgs/Header header
PersonState[] persons       # people present (or gone for less than departure_s)
SocialGroup[] groups
