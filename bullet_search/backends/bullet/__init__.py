"""The PyBullet backend: the only package that imports pybullet (SPEC section 3)."""

from bullet_search.backends.bullet.backend import BulletBackend

__all__ = ["BulletBackend"]
