"""Ready study files shipped with the package (``bridgedyn study NAME --out DIR``).

Kept apart from the scenario examples of the parent package, which lists every
TOML file of its own folder as a scenario.
"""

from __future__ import annotations

from bridgedyn.inputs.examples import ShippedFiles

_STUDIES = ShippedFiles(__name__, "study", "must be a study file or one of")
names, text = _STUDIES.names, _STUDIES.text
