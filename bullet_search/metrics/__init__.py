"""Ground-truth measures of a run: coverage, the time budget τ and A(τ), where A(τ) went."""
