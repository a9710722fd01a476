"""Whole columns from the extension to pandas DataFrames (no per-cell work)."""

from __future__ import annotations

from typing import Any, List, Sequence, Tuple

import numpy as np
import pandas as pd

_DTYPES = {"f8": np.float64, "i8": np.int64, "b1": np.bool_}


def frame(columns: Sequence[Tuple[str, str, Any]]) -> pd.DataFrame:
    """A DataFrame from ``(name, kind, data)`` columns: ``data`` is the column's native-endian
    bytes for ``f8`` / ``i8`` / ``b1`` (one ``numpy.frombuffer`` each), a list of
    ``str | None`` for ``str`` (an ``object`` column)."""
    data = {}
    names: List[str] = []
    for name, kind, values in columns:
        names.append(name)
        if kind == "str":
            data[name] = np.array(values, dtype=object)
        else:
            data[name] = np.frombuffer(values, dtype=_DTYPES[kind]).copy()
    return pd.DataFrame(data, columns=names)
