"""A run's time series as files: ``timeseries.csv`` (the default), ``.npz``, ``.parquet``, ``.mat``.

Every format keeps every bit. The CSV writes each float as its shortest text that reads back to
the same double, in 0.1.0's layout (a header row, CR LF line ends). orjson formats the whole
table in one C call (Ryu's shortest round trip; about 0.1 µs per value, a sixth of Python's
``repr`` in ``csv.writer``, and no pyarrow to import); its text differs from ``repr`` only in how
some exponents look (``0.00001`` for ``1e-05``, ``1e-7`` for ``1e-07``): the same numbers. JSON
has no NaN or infinity, so a table holding one is written as 0.1.0 wrote it, ``repr`` per value
(``nan``, ``inf``), one ``%`` operation per row. Parquet (pyarrow, imported only
when asked) stores the doubles byte-stream split and zstd-compressed, the most compact of the
four (≈ 75 % of the raw doubles, ≈ 30 % of the CSV: the last digits of a simulated double are
noise to a compressor); the report keeps its runs as float32 Parquet (≈ 13 % of the CSV).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

FORMATS = ("csv", "npz", "parquet", "mat")


def check_formats(formats) -> tuple[str, ...]:
    """The output formats, or a one-line error naming the first unknown one."""
    for fmt in formats:
        if fmt not in FORMATS:
            raise ValueError(f"format: must be one of {', '.join(FORMATS)}, got {fmt!r}")
    return tuple(formats)


def _rows_text(table: np.ndarray) -> bytes:
    """The rows of a 2-D float table as CSV text, each value its shortest exact form."""
    if np.isfinite(table).all():
        import orjson

        text = orjson.dumps(table, option=orjson.OPT_SERIALIZE_NUMPY)  # b"[[a,b],[c,d]]"
        return text[2:-2].replace(b"],[", b"\r\n") + b"\r\n"
    pattern = ",".join(["%r"] * table.shape[1])
    return ("\r\n".join([pattern % tuple(row) for row in table.tolist()]) + "\r\n").encode()


def write_csv(columns: dict[str, np.ndarray], path) -> Path:
    """``columns`` (equal-length 1-D arrays) as CSV, one column each, every float exact."""
    path = Path(path)
    names = list(columns)
    table = np.column_stack([np.asarray(columns[k], float) for k in names]) if names else np.zeros((0, 0))
    with open(path, "wb") as fh:
        fh.write((",".join(names) + "\r\n").encode())
        if table.size:
            fh.write(_rows_text(np.ascontiguousarray(table)))
    return path


def write_parquet(columns: dict[str, np.ndarray], path, dtype=np.float64) -> Path:
    """``columns`` as one Parquet table (byte-stream split, zstd).

    ``dtype=np.float32`` keeps 7 significant digits in 40 % of the space, for series kept to be
    looked at whose exact values a rerun of their ``scenario.toml`` gives back (the report's runs).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = Path(path)
    pq.write_table(
        pa.table({k: np.asarray(v, dtype) for k, v in columns.items()}),
        path,
        compression="zstd",
        use_dictionary=False,
        use_byte_stream_split=True,
    )
    return path


def write_npz(columns: dict[str, np.ndarray], path) -> Path:
    path = Path(path)
    np.savez_compressed(path, **columns)
    return path


def write_mat(columns: dict[str, np.ndarray], path) -> Path:
    from scipy.io import savemat

    path = Path(path)
    savemat(path, {k.replace("-", "_"): v for k, v in columns.items()})
    return path


WRITERS = {"csv": write_csv, "npz": write_npz, "parquet": write_parquet, "mat": write_mat}


def write(columns: dict[str, np.ndarray], out_dir, formats=("csv",), stem: str = "timeseries") -> list[Path]:
    """Write ``out_dir/<stem>.<format>`` for each of ``formats`` (see :data:`FORMATS`)."""
    check_formats(formats)
    out = Path(out_dir)
    return [WRITERS[fmt](columns, out / f"{stem}.{fmt}") for fmt in formats]


def read(path) -> dict[str, np.ndarray]:
    """Read a time-series file of any of :data:`FORMATS` but MAT back into named columns."""
    path = Path(path)
    if path.suffix == ".npz":
        with np.load(path) as z:
            return {k: z[k] for k in z.files}
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        return {k: table[k].to_numpy() for k in table.column_names}
    with open(path) as fh:
        header = fh.readline().rstrip("\r\n").split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {k: data[:, i] for i, k in enumerate(header)}
