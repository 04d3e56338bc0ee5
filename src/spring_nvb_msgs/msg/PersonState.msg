# The social state of one person relative to the robot (from ROS4HRI), in SocialState.
string id                   # ROS4HRI person id
float32 x                   # position in map (m)
float32 y
float32 distance            # to the robot's base (m)
float32 gaze_angle          # angle between the person's heading and the direction to the robot (rad)
float32 bearing             # direction of the person in the robot's frame (rad, 0 = ahead)
float32 speed               # m/s
string posture              # standing | sitting | crouching | laying | other
string group_id             # "" if in no group
bool speaking
bool facing                 # facing the robot (|gaze_angle| within the tolerance)
bool wants_to_interact      # geometric estimate (standing, close, facing for a while)
string reason               # why (or why not yet) wants_to_interact
uint8 engagement            # hri_msgs/EngagementLevel code: 0 unknown, 1 disengaged, 2 engaging, 3 engaged, 4 disengaging
float32 engagement_score    # windowed visual-social engagement score, 0..1
time first_seen             # arrival time
