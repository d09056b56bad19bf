"""The PyBullet backend: the only package that imports pybullet (docs/design.md)."""

from bullet_search.backends.bullet.backend import BulletBackend

__all__ = ["BulletBackend"]
