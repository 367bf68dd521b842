"""The shipped ``use:`` templates (``<name>.yaml`` in this folder; entry point group ``animat.templates``)."""
