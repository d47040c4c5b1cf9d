"""The bundled meshes and poses (package data), made by ``scripts/generate_assets.py``."""
