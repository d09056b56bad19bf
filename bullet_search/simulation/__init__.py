"""One run: the tick loop in phases, the meeting phase, snapshots, the Result and its files."""
