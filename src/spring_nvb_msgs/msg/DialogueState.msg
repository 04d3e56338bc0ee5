# The conversational system's state, on /dialogue/state (consumed by the interaction manager).
std_msgs/Header header
Conversation[] conversations
