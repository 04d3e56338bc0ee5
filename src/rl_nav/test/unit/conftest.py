"""One torch thread: the tiny networks here run 10-20x faster on a busy 2-core machine than with
torch's default of one thread per core fighting other processes for them."""

import torch

torch.set_num_threads(1)
