"""Head look-at action server and the eyes-and-head gaze manager."""
