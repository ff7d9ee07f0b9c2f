"""``python -m floatline`` runs the command line."""

from floatline.cli import app

app()
