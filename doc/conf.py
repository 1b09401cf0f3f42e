"""Sphinx configuration of rotor_vib's reference (``make docs``; the layout rosdoc2 builds).

The pages are MyST Markdown beside this file; the Python API comes from the package's docstrings
(autodoc, autosummary), not written twice. Warnings are errors (``make docs`` passes ``-W``).
"""

from pathlib import Path
import shutil
import sys
import xml.etree.ElementTree as ET

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
# autosummary's stubs are written afresh each build: a stub of a module since renamed would
# otherwise stay and be built as an orphan page (a warning, an error with -W)
shutil.rmtree(Path(__file__).resolve().parent / 'generated', ignore_errors=True)

_package = ET.parse(ROOT / 'package.xml').getroot()
project = _package.findtext('name')
release = version = _package.findtext('version')
author = ', '.join(m.text for m in _package.findall('maintainer'))
copyright = f'2026, {author}'  # noqa: A001 - Sphinx's name

extensions = [
    'myst_parser',
    'sphinx.ext.autodoc',
    'sphinx.ext.autosummary',
    'sphinx.ext.napoleon',
]
source_suffix = {'.md': 'markdown', '.rst': 'restructuredtext'}  # .rst: autosummary's stubs
master_doc = 'index'
exclude_patterns = ['_build']
myst_heading_anchors = 3
autosummary_generate = True
autodoc_default_options = {'members': True, 'undoc-members': False}
autodoc_mock_imports = []
html_theme = 'alabaster'
html_static_path = []
