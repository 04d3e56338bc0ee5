# One conversation the conversational system keeps.
string id
bool active                 # false once it ended (idle for a while)
string[] participants       # person ids (and "robot")
Utterance[] utterances      # every utterance so far, oldest first
