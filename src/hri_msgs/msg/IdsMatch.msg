# A possible match between two ROS4HRI ids (face, body, voice, person), on /humans/candidate_matches.
# confidence == 0 means the two ids are *not* associated.
int8 UNSET=0
int8 PERSON=1
int8 FACE=2
int8 BODY=3
int8 VOICE=4
string id1
int8 id1_type    # one of the constants above
string id2
int8 id2_type
float32 confidence
