"""The time-series writers (issue 22 item 3): every format reads back to the same bits, and the
CSV has 0.1.0's layout (``csv.writer`` over ``tolist()``): the same header, rows and cells, each
cell the same number (byte for byte the same text where the table holds a NaN or infinity, which
takes 0.1.0's own path), so scripts reading it see no change.

The columns are drawn by hypothesis over every finite double (subnormals, ±0, the extremes) plus
NaN and ±inf, so a writer that rounds, drops a sign or trims a digit fails here.
"""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aerobalance import timeseries

SPECIAL = (np.nan, np.inf, -np.inf, -0.0, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308)


def _bits(columns):
    return {k: np.asarray(v, float).view(np.int64) for k, v in columns.items()}


def _same(a, b):
    """Equal names, order and bits; NaN equal to NaN (its payload is not part of the format)."""
    assert list(a) == list(b)
    for k in a:
        x, y = np.asarray(a[k], float), np.asarray(b[k], float)
        nan = np.isnan(x)
        assert (np.isnan(y) == nan).all(), k
        assert np.array_equal(x[~nan].view(np.int64), y[~nan].view(np.int64)), k


def _csv_0_1_0(columns) -> str:
    """The 0.1.0 writer (results.Result.save before issue 22), as the reference for the bytes."""
    fh = io.StringIO(newline="")
    w = csv.writer(fh)
    names = list(columns)
    w.writerow(names)
    w.writerows(np.column_stack([columns[k] for k in names]).tolist())
    return fh.getvalue()


doubles = st.floats(allow_nan=False, allow_infinity=False, allow_subnormal=True, width=64)


@st.composite
def column_sets(draw, special=True):
    rows = draw(st.integers(1, 40))
    names = draw(st.lists(st.from_regex(r"[a-z][a-z0-9_]{0,8}", fullmatch=True), min_size=1, max_size=6, unique=True))
    values = (
        st.one_of(doubles, st.sampled_from(SPECIAL))
        if special
        else st.one_of(doubles, st.sampled_from([v for v in SPECIAL if np.isfinite(v)]))
    )
    return {name: np.array(draw(st.lists(values, min_size=rows, max_size=rows)), float) for name in names}


def _cells(text: str):
    return [line.split(",") for line in text.split("\r\n")]


@settings(max_examples=60, deadline=None)
@given(column_sets(special=False))
def test_csv_of_finite_values_reads_back_to_the_same_bits_in_0_1_0s_layout(tmp_path_factory, columns):
    path = timeseries.write_csv(columns, tmp_path_factory.mktemp("csv") / "timeseries.csv")
    ours, theirs = _cells(path.read_bytes().decode()), _cells(_csv_0_1_0(columns))
    assert ours[0] == theirs[0] and len(ours) == len(theirs)
    for a, b in zip(ours[1:], theirs[1:]):
        assert len(a) == len(b)
        assert [float(x) for x in a if x] == [float(x) for x in b if x]  # -0.0 == 0.0: the bits below
    _same(timeseries.read(path), columns)


@settings(max_examples=40, deadline=None)
@given(column_sets())
def test_csv_with_nan_or_infinity_is_0_1_0s_bytes(tmp_path_factory, columns):
    columns[next(iter(columns))][0] = np.nan
    path = timeseries.write_csv(columns, tmp_path_factory.mktemp("csv") / "timeseries.csv")
    assert path.read_bytes().decode() == _csv_0_1_0(columns)
    _same(timeseries.read(path), columns)


@pytest.mark.parametrize("fmt", ["npz", "parquet"])
@settings(max_examples=20, deadline=None)
@given(columns=column_sets())
def test_binary_formats_read_back_to_the_same_bits(tmp_path_factory, fmt, columns):
    (path,) = timeseries.write(columns, tmp_path_factory.mktemp(fmt), (fmt,))
    _same(timeseries.read(path), columns)


def test_an_unknown_format_names_the_field_and_the_choices(tmp_path):
    with pytest.raises(ValueError, match=r"format: must be one of csv, npz, parquet, mat, got 'xlsx'"):
        timeseries.write({"t": np.zeros(2)}, tmp_path, ("csv", "xlsx"))
    assert not list(tmp_path.iterdir())  # checked before anything is written
