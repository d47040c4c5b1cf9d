"""The asset generator's modules (``scripts/generate_assets.py`` runs them); see that script."""
