"""How robots decide: the Strategy/Agent interface, registry, typed parameters, the strategies."""
