"""Bitwise comparison of DataFrames (float columns compared as their 64-bit patterns)."""

from __future__ import annotations

import numpy as np
import pandas as pd


def assert_same_bits(got: pd.DataFrame, expected: pd.DataFrame) -> None:
    """Same column names in the same order, same length, and every float column equal bit
    for bit (NaN where NaN); other columns equal (a missing cell on both sides is equal)."""
    assert list(got.columns) == list(expected.columns)
    assert len(got) == len(expected)
    for name in got.columns:
        a, b = got[name].to_numpy(), expected[name].to_numpy()
        if a.dtype == np.float64 or b.dtype == np.float64:
            a64, b64 = a.astype(np.float64), b.astype(np.float64)
            nan_a, nan_b = np.isnan(a64), np.isnan(b64)
            assert (nan_a == nan_b).all(), name
            assert np.array_equal(a64[~nan_a].view(np.int64), b64[~nan_b].view(np.int64)), name
        else:
            na, nb = pd.isna(got[name]).to_numpy(), pd.isna(expected[name]).to_numpy()
            assert (na == nb).all(), name
            assert list(a[~na]) == list(b[~nb]), name


def _parsed(cells: list):
    """One CSV column as the command line's values: int64 when every cell is an integer,
    float64 when every cell is a number or empty (NaN, and some cell not; parsed by Python's correctly rounded
    ``float``, so a shortest round-trip number gives back its bits), else text (``None`` for an
    empty cell; a column of empty cells is text)."""
    if not any(cells):
        return np.array([None] * len(cells), dtype=object)
    try:
        return np.array([int(c) for c in cells], dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(c) if c else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array([c if c else None for c in cells], dtype=object)


def read_csv(path) -> pd.DataFrame:
    """A CSV of the command line, every number parsed exactly (the files hold shortest
    round-trip numbers), whatever pandas' own float parser does."""
    raw = pd.read_csv(path, dtype=str, keep_default_na=False)
    return pd.DataFrame({c: _parsed(list(raw[c])) for c in raw.columns}, columns=list(raw.columns))
