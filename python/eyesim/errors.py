"""eyesim's own exceptions."""


class ModelError(ValueError):
    """A model (or model file) describes physics eyesim does not support, or is malformed."""
