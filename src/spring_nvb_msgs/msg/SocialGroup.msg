# A group of people (F-formation), in SocialState.
string id
string[] members            # person ids
