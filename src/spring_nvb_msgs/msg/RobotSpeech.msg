# What the robot says (the say behaviour), on /interaction_manager/robot_speech.
std_msgs/Header header
string text
string addressee            # person or group id it speaks to ("" if none)
string wav_path             # the speech synthesised to a WAV file (espeak-ng), "" if synthesis failed
float32 duration            # length of the WAV (s)
