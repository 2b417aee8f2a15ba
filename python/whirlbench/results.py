"""Reading a bench run's results.json (schema bench/harness/results.schema.json).

    res = whirlbench.results.load("results/results.json")   # or the run's folder
    res.records            # one flat dict per case
    res.dataframe()        # the same as a pandas DataFrame (pandas is optional)
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional

SCHEMA = "whirlbench-results"


def _flatten(prefix: str, value: Any, out: Dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else k, v, out)
    else:
        out[prefix] = value


def _record(case: Dict[str, Any]) -> Dict[str, Any]:
    """One case as a flat record: identity and status first, then measured.*, reference.*,
    errors.*, params.*, scene.*, settings.*, health.*, timing.* (dotted names); the checks as
    check.<name> (value) and check.<name>.passed; series are left out (Results.cases keeps them)."""
    c = case.get("case", {})
    rec: Dict[str, Any] = {
        "id": case.get("id"),
        "experiment": case.get("experiment"),
        "engine": case.get("engine"),
        "variant": c.get("variant", ""),
        "label": case.get("label"),
        "order": case.get("order"),
        "status": case.get("status"),
        "reason": case.get("reason"),
        "error": case.get("errors", {}).get("primary"),
    }
    for part in ("measured", "reference", "errors", "health", "timing"):
        _flatten(part, case.get(part, {}), rec)
    for part in ("params", "scene", "settings"):
        _flatten(part, c.get(part, {}), rec)
    for chk in case.get("checks", []):
        rec[f"check.{chk['name']}"] = chk.get("value")
        rec[f"check.{chk['name']}.passed"] = chk.get("passed")
    return rec


@dataclass
class Results:
    """A loaded run: the document's parts and one flat record per case."""

    path: Path
    document: Dict[str, Any]
    records: List[Dict[str, Any]]
    exit_status: Optional[int] = None
    extra: Dict[str, Any] = field(default_factory=dict)

    @property
    def cases(self) -> List[Dict[str, Any]]:
        """The case records as written (with checks and series)."""
        return self.document["cases"]

    @property
    def experiments(self) -> List[Dict[str, Any]]:
        return self.document["experiments"]

    @property
    def provenance(self) -> Dict[str, Any]:
        return self.document["provenance"]

    @property
    def run(self) -> Dict[str, Any]:
        return self.document["run"]

    @property
    def units(self) -> Dict[str, str]:
        return self.document["units"]

    def select(self, **where) -> List[Dict[str, Any]]:
        """The records whose fields equal the given values, e.g. select(experiment="restitution")."""
        return [r for r in self.records if all(r.get(k) == v for k, v in where.items())]

    def dataframe(self):
        """The records as a pandas DataFrame; ImportError naming python3-pandas without pandas."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Results.dataframe needs pandas (Debian: python3-pandas); the "
                              "records are in Results.records") from e
        return pd.DataFrame.from_records(self.records)

    def __len__(self) -> int:
        return len(self.records)


def load(path) -> Results:
    """Read a run's results.json (or the folder holding it) into Results.

    Raises ValueError naming the file when it is not a whirlbench results document (wrong
    "schema"), and FileNotFoundError when it does not exist."""
    p = Path(path)
    if p.is_dir():
        p = p / "results.json"
    with open(p, encoding="utf-8") as f:
        doc = json.load(f)
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        got = doc.get("schema") if isinstance(doc, dict) else type(doc).__name__
        raise ValueError(f"{p}: not a whirlbench results document (schema {got!r}, expected "
                         f"{SCHEMA!r})")
    return Results(path=p, document=doc, records=[_record(c) for c in doc.get("cases", [])])
