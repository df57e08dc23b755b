"""Columns as a pandas DataFrame when pandas is installed, else as a dict of NumPy arrays."""
import csv

import numpy as np


def table(columns):
    try:
        import pandas
    except ImportError:
        return {k: np.asarray(v) for k, v in columns.items()}
    return pandas.DataFrame(columns)


def read_csv(path):
    """A CSV file of sipdem (summary.csv, discharge.csv, series.csv) as table() gives it:
    numeric columns as numbers, the others as strings."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        values = [r[k] if k < len(r) else "" for r in body]
        try:
            columns[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            columns[name] = np.array(values)
    return table(columns)
