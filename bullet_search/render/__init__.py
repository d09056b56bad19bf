"""What a run looks like: plots, video, replay, the live window and the run folder."""
