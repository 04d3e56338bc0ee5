"""ARI's gesture library and the gesture action server (iconic gestures; co-speech later)."""
