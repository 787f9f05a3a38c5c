"""Independent engines for validation (docs/validation.md): the same model in MuJoCo and Pinocchio.

Nothing in the core package imports this subpackage; only the tests and the CLI do, so
``mujoco`` and ``pin`` stay optional dependencies (``pip install aerobalance[validation]``).

* :mod:`aerobalance.validation.mjcf`: ``to_mjcf(model)`` generates MJCF XML (never written by hand).
* :mod:`aerobalance.validation.pinocchio_model`: ``to_pinocchio(model)`` builds a ``pin.Model``.
"""
