"""The ``gyrodyn`` command line."""
