"""Session-wide set-up: the docs' plug-in law is registered before collection, so the law
conformance suite enrols it like the study's laws (docs/extending.md)."""

import tempfile
from pathlib import Path

from plugins import load_docs_plugin

_PLUGIN_DIR = Path(tempfile.mkdtemp(prefix="aerobalance-plugin-"))
load_docs_plugin(_PLUGIN_DIR)
