"""The example projects, installed as the package data of ``cpm.examples`` (pyproject.toml maps
this folder there; ``cpm examples`` lists and copies them; cpm/resources.py finds them)."""
