"""Co-speech gestures (ROS-free): data, the trimodal generator, and the Fréchet Gesture Distance.

After Yoon et al., "Speech Gesture Generation from the Trimodal Context of Text, Audio, and
Speaker Identity" (SIGGRAPH Asia 2020), with the seed's all-MiniLM-L6-v2 sentence encoder for the
text. Modules, one job each:

- ``skeleton``: Yoon's 10-joint upper body, direction vectors, sample sizes (15 fps, 34 frames).
- ``sentences``, ``speech``, ``motion``, ``dataset``: the generated training data (espeak-ng).
- ``embeddings``: the sentence encoder and its cache. ``ted``: a loader for Yoon's TED layout.
- ``model``, ``training``, ``inference``: the GAN, its losses and steps, long utterances.
- ``fgd``, ``evaluation``: the pose autoencoder, FGD, MAE, acceleration, the ablation table.
"""
