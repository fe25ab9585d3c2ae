"""vfbench from Python.

The simulated reproduction of "A Probabilistic Approach to Multi-Modal Adaptive Virtual
Fixtures" (Mühlbauer et al., RA-L 2024): trials and studies as records and data frames, the
controller's tick on numpy arrays, and a Gymnasium environment, ``vfbench/Insertion-v0``, in
which an agent sets the fixture's arbitration while the simulated operator holds the input
device (python/README.md).

Every function runs the same Rust code as the ``vfbench`` command: ``trial`` returns the record
``vfbench trial`` prints for the same configuration, bit for bit. Bad input raises
``ValueError`` with vfbench's message (a setting's path, bounds and unit).
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Optional, Union

# Mesa's software rasteriser draws in the drawing thread, as the vfbench command sets it (the
# frames are the same either way; trial/src/rasteriser.rs): set before the first GL context.
os.environ.setdefault("LP_NUM_THREADS", "0")

from . import _native  # noqa: E402
from . import controller  # noqa: E402

__all__ = ["trial", "trial_from_study", "study", "load", "controller", "CONDITIONS", "MAX_FIXTURE_SCALE"]

#: The fixture designs a trial can run under (``vfbench trial --condition``).
CONDITIONS = (
    "prob-multi-modal",
    "prob-visual-servoing",
    "multi-modal",
    "no-fixture",
    "constant-stiffness",
    "likelihood-library",
    "hard-switch",
    "scaled-sum",
    "framework-visual-servoing",
    "framework-ds-visual-servoing",
    "framework-semi-automated",
    "framework-automated-trajectory",
)

#: The largest share of the fixture wrench the environment's action may set.
MAX_FIXTURE_SCALE: float = _native.MAX_FIXTURE_SCALE


def trial_config(condition: str, seed: int = 1, participant_seed: Optional[int] = None, **settings: Any) -> str:
    """The JSON of a trial's configuration, checked as ``vfbench trial`` checks it (ValueError
    naming the setting, its bounds and unit)."""
    if not isinstance(condition, str):
        raise ValueError(f"condition must be one of {', '.join(CONDITIONS)}; got {condition!r}")
    for name, value in (("seed", seed), ("participant_seed", participant_seed)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2**64):
            raise ValueError(f"{name} must be an integer within [0, 2^64); got {value!r}")
    _refuse_non_finite(settings, "trial")
    config: dict[str, Any] = {"condition": condition, "seed": seed, "settings": settings}
    if participant_seed is not None:
        config["participant_seed"] = participant_seed
    text = json.dumps(config, allow_nan=False)
    _native.check_trial_config(text)
    return text


def _refuse_non_finite(value: Any, path: str) -> None:
    """JSON has no NaN or infinity: such a setting is refused here, with its range as vfbench
    states it."""
    if isinstance(value, float) and not math.isfinite(value):
        known = _native.setting_range(path)
        if known is None:
            raise ValueError(f"{path} must be a finite number, got {value}")
        interval, unit = known
        raise ValueError(f"{path} must be within {interval} {unit}, got {value}")
    if isinstance(value, dict):
        for key, item in value.items():
            _refuse_non_finite(item, f"{path}.{key}")
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            _refuse_non_finite(item, f"{path}[{i}]")


def trial(condition: str, seed: int = 1, participant_seed: Optional[int] = None, with_costs: bool = False, **settings: Any) -> dict:
    """Runs one trial and returns its record: the metrics, the participant, the resolved
    configuration and the revisions (what ``vfbench trial --condition CONDITION --seed SEED``
    prints with the same settings). ``settings`` are fields of the trial settings
    (``time_limit_s=30``, ``link={"profile": "geo-relay", "coupling": "tdpa"}``, …)."""
    return json.loads(_native.trial(trial_config(condition, seed, participant_seed, **settings), with_costs))


def trial_from_study(folder: Union[str, os.PathLike], trial_id: str, with_costs: bool = False) -> dict:
    """Runs trial ``trial_id`` of a study folder again with the study's settings and seeds
    (``vfbench trial --from-study FOLDER --id ID``) and returns its record."""
    return json.loads(_native.trial(_native.study_trial_config(os.fspath(folder), trial_id), with_costs))


def study(out: Union[str, os.PathLike], config: Optional[dict] = None, threads: Optional[int] = None, figures: bool = False, frame: bool = True):
    """Runs a study (the default one, or ``config``: the fields of a study configuration, as
    ``vfbench study --config`` reads them) into the folder ``out`` (resumable: trials it already
    holds are kept) and returns its records (see :func:`load`)."""
    _native.study(os.fspath(out), None if config is None else json.dumps(config), threads, figures)
    return load(out, frame=frame)


def load(folder: Union[str, os.PathLike], frame: bool = True):
    """The trial records of a study folder (its ``trials.jsonl``): a pandas DataFrame with one
    row per trial and the nested fields flattened (``metrics.success``, …) when pandas is
    installed and ``frame`` is true, else a list of dicts."""
    path = Path(folder) / "trials.jsonl"
    if not path.is_file():
        raise ValueError(f"{folder}: not a study folder (no trials.jsonl)")
    records = []
    with path.open(encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            if line.strip():
                try:
                    records.append(json.loads(line))
                except json.JSONDecodeError as e:
                    raise ValueError(f"{path}:{number}: not a JSON record ({e})") from None
    if not frame:
        return records
    try:
        import pandas
    except ImportError:
        return records
    return pandas.json_normalize(records)


try:  # The Gymnasium environment, where Gymnasium is installed.
    import gymnasium as _gymnasium

    if "vfbench/Insertion-v0" not in _gymnasium.registry:
        _gymnasium.register(id="vfbench/Insertion-v0", entry_point="vfbench.env:InsertionEnv")
except ImportError:  # pragma: no cover - gymnasium is optional
    pass
