"""The model layer: what a CompuCell3D model is, in plain Python (no numba, no lxml).

Every other layer may import it and it imports none of them (docs/architecture.md):
the muParser expression compiler (``expr``), close-match hints for names (``names``).
"""
