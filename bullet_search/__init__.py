"""bullet-search: multi-robot search by solitary robots, in PyBullet and in the gridworld."""

__version__ = "0.1.0"
