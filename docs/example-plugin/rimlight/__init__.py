"""The rim-light plugin package (shaderplay loads ./effect.py from this folder)."""
