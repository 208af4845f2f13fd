"""One module per figure; each follows the contract documented in :mod:`compare.registry`.

Modules are imported lazily through the registry, never from here.
"""
