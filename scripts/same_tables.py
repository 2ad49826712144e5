#!/usr/bin/env python3
"""Checks that two results folders of the same study hold the same tables, value for value.

usage: same_tables.py BEFORE AFTER [--new-column NAME ...]

Every `*.parquet` of either folder must be in both and equal under pyarrow's `Table.equals`
(schema, column order, types and every value; the files' key-value metadata, which holds the
git commit, is not compared). `elapsed_s` (wall time) is dropped from `cases`. A column named
by `--new-column` may be in AFTER only: it is dropped before the comparison, after checking it
is empty in every case whose status is `ok`. Exits 1 with the first difference of each table.
"""
import argparse
import pathlib
import sys

import pyarrow.compute as pc
import pyarrow.parquet as pq


def load(path, drop):
    t = pq.read_table(path)
    return t.drop_columns([c for c in drop if c in t.column_names])


def first_difference(a, b):
    if a.schema.names != b.schema.names:
        return f"columns {a.schema.names} against {b.schema.names}"
    if a.schema != b.schema:
        return f"schema\n{a.schema}\nagainst\n{b.schema}"
    if a.num_rows != b.num_rows:
        return f"{a.num_rows} rows against {b.num_rows}"
    for name in a.column_names:
        x, y = a[name].combine_chunks(), b[name].combine_chunks()
        if not x.equals(y):
            for i in range(len(x)):
                if x[i] != y[i] and not (x[i].is_valid is False and y[i].is_valid is False):
                    return f"column {name}, row {i}: {x[i]} against {y[i]}"
            return f"column {name} differs"
    return None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("before", type=pathlib.Path)
    p.add_argument("after", type=pathlib.Path)
    p.add_argument("--new-column", action="append", default=[])
    args = p.parse_args()
    names = sorted({f.name for d in (args.before, args.after) for f in d.glob("*.parquet")})
    bad = 0
    for name in names:
        a, b = args.before / name, args.after / name
        if not a.exists() or not b.exists():
            print(f"{name}: only in {'AFTER' if b.exists() else 'BEFORE'}")
            bad += 1
            continue
        drop = ["elapsed_s"] if name == "cases.parquet" else []
        before = load(a, drop)
        after = pq.read_table(b)
        for column in args.new_column:
            if column in after.column_names and column not in before.column_names:
                if "status" in after.column_names:
                    ok = pc.equal(after["status"], "ok")
                    filled = pc.sum(pc.and_(ok, pc.is_valid(after[column]))).as_py() or 0
                    if filled:
                        print(f"{name}: new column {column} filled in {filled} ok case(s)")
                        bad += 1
                after = after.drop_columns([column])
        after = after.drop_columns([c for c in drop if c in after.column_names])
        if before.equals(after):
            print(f"{name}: equal ({before.num_rows} rows, {before.num_columns} columns)")
        else:
            print(f"{name}: DIFFERENT: {first_difference(before, after)}")
            bad += 1
    if not names:
        print("no tables found")
        bad += 1
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
