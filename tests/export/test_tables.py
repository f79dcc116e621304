"""Load-table CSV, JSON and Markdown: reload to the printed precision, deterministic, bad input."""

from __future__ import annotations

import csv
import dataclasses
import json
import math

import numpy as np
import pytest

from envelope.errors import InputError
from envelope.loads import COLUMN_FIELDS, load_table, load_tables
from export.tables import (
    ASCENT_COLUMNS,
    COLUMN_NAMES,
    ascent_table_csv,
    load_table_csv,
    load_tables_json,
    load_tables_markdown,
)
from tests.helpers import written
from tests.shapes import heavy_lift

HALF_ULP = 5e-7 * (1 + 1e-9)  # 6 decimals


@pytest.fixture(scope="module")
def tables():
    b, states = heavy_lift()
    design = load_table(b, n_tendons=159, stations=41)
    return design, load_tables(b, states, n_tendons=159, stations=41), states


def _no_nan(token: str) -> float:
    raise AssertionError(f"JSON holds {token}")


def test_csv_reloads_to_the_printed_precision(tables, tmp_path):
    design, ascent, _ = tables
    for i, t in enumerate((design, *ascent)):
        path = written(tmp_path / f"loads_{i}.csv", load_table_csv(t))
        with path.open(newline="") as fh:
            header = next(csv.reader(fh))
        assert header == ["station", "s_m", "r_m", "z_m", "theta_deg", "Q_N_per_rad",
                          "tendon_load_N", "pressure_Pa", "gore_width_m"]
        data = np.genfromtxt(path, delimiter=",", names=True)
        assert data.shape == (t.n_stations,)
        np.testing.assert_array_equal(data["station"], np.arange(1, t.n_stations + 1))
        for field in COLUMN_FIELDS:
            np.testing.assert_allclose(data[COLUMN_NAMES[field]], getattr(t, field), rtol=0,
                                       atol=HALF_ULP, err_msg=field)
        text = path.read_text()
        assert "-0.000000," not in text and not text.endswith("-0.000000\n")


def test_ascent_csv_reloads_the_state_summaries(tables, tmp_path):
    _, _, states = tables
    path = written(tmp_path / "ascent.csv", ascent_table_csv(states))
    data = np.genfromtxt(path, delimiter=",", names=True)
    assert data.dtype.names == ASCENT_COLUMNS and data.shape == (len(states),)
    for row, st in zip(data, states, strict=True):
        for key, value in st.summary().items():
            assert row[key] == pytest.approx(value, abs=HALF_ULP), key
    assert ascent_table_csv([]) == ",".join(ASCENT_COLUMNS) + "\n"


def test_json_parses_with_the_documented_layout_and_exact_values(tables):
    design, ascent, _ = tables
    doc = json.loads(load_tables_json(design, ascent), parse_constant=_no_nan)
    assert list(doc) == ["format", "version", "design", "ascent"]
    assert doc["format"] == "balloon-load-tables" and doc["version"] == 1
    assert len(doc["ascent"]) == len(ascent)
    for obj, t in zip((doc["design"], *doc["ascent"]), (design, *ascent), strict=True):
        assert list(obj) == ["summary", "columns"]
        assert list(obj["summary"]) == list(t.summary())
        for key, value in t.summary().items():
            assert obj["summary"][key] == value, key  # full precision round trip
        assert list(obj["columns"]) == list(COLUMN_NAMES.values())
        for field, name in COLUMN_NAMES.items():
            assert obj["columns"][name] == getattr(t, field).tolist()
    assert doc["design"]["summary"]["altitude_m"] is None
    assert doc["ascent"][0]["summary"]["altitude_m"] == 0.0
    assert doc["design"]["summary"]["n_tendons"] == 159


def test_json_writes_null_for_nan_and_infinity(tables):
    design, _, _ = tables
    bad = dataclasses.replace(design, apex_pressure=math.nan, s_at_max=math.inf)
    text = load_tables_json(bad)
    assert "NaN" not in text and "Infinity" not in text
    s = json.loads(text, parse_constant=_no_nan)["design"]["summary"]
    assert s["apex_pressure_Pa"] is None and s["s_at_max_tendon_load_m"] is None


def test_markdown_has_the_summary_rows_and_the_ascent_table(tables):
    design, ascent, _ = tables
    md = load_tables_markdown(design, ascent, title="Heavy lift")
    assert md.startswith("# Heavy lift\n") and md.endswith("\n")
    assert md.count("## ") == 2 + len(ascent)  # ascent table, design, one per altitude
    assert "## Design shape (float)" in md and "## Altitude 0 m (tau = " in md
    assert "## Altitude 37200 m (design shape, float)" in md
    for label in ("Max tendon load", "Apex pressure", "Volume", "Surface area", "Height",
                  "Diameter", "Meridian length l", "Base angle theta0", "Tendon load at apex",
                  "Apex tension, all tendons", "Vertical tendon force at base"):
        assert md.count(f"| {label} |") == 1 + len(ascent), label
    # five significant figures
    assert f"| Max tendon load | {design.tendon_load_max:.5g} | N |" in md
    assert f"| Tendons | {design.n_tendons} |  |" in md
    head = md.index("| Altitude (m) | tau | theta0 (deg) | Zero-pressure level (m) |")
    rows = md[head:].split("\n\n")[0].splitlines()
    assert len(rows) == 2 + len(ascent) and rows[2].startswith("| 0 | ")
    assert rows[-1].startswith("| 37200 | 1.0000 | ")
    assert "NaN" not in md and "nan" not in md
    only = load_tables_markdown(design)
    assert "## Ascent" not in only and "| Max tendon load |" in only


def test_two_serialisations_give_identical_text_and_bytes(tables, tmp_path):
    design, ascent, states = tables
    # The same balloon sized and its ascent solved afresh (heavy_lift itself is cached).
    b, st = heavy_lift.__wrapped__()
    assert st is not states and st[0] is not states[0]
    again = load_tables(b, st, n_tendons=159, stations=41)
    assert load_table_csv(design) == load_table_csv(load_table(b, n_tendons=159, stations=41))
    assert load_tables_json(design, ascent) == load_tables_json(design, again)
    assert load_tables_markdown(design, ascent) == load_tables_markdown(design, again)
    assert ascent_table_csv(states) == ascent_table_csv(st)
    assert all("\r" not in text for text in (load_tables_json(design, ascent),
                                              load_tables_markdown(design, ascent)))


def test_bad_input_raises(tables):
    design, ascent, states = tables
    b, _ = heavy_lift()
    with pytest.raises(InputError, match=r"n_tendons = 2 is out of range"):
        load_table_csv(load_table(b, n_tendons=2))
    with pytest.raises(InputError, match=r"stations = 1 is out of range"):
        load_tables_json(design, load_tables(b, states, n_tendons=12, stations=1))
    with pytest.raises(InputError, match="not a LoadTable"):
        load_table_csv(b)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"ascent_tables\[1\] is not a LoadTable"):
        load_tables_json(design, [ascent[0], states[0]])
    with pytest.raises(InputError, match="design_table is not a LoadTable"):
        load_tables_markdown(None, ascent)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"states\[0\] is not an AscentState"):
        ascent_table_csv([design])  # type: ignore[list-item]


def test_column_formatting_matches_the_scalar_one() -> None:
    """The column-at-once formatting of the CSV cells gives each value's scalar text:
    negative zero and values that round to it without a sign, NaN and inf empty."""
    from export.tables import _fixed, _fixed_column

    rng = np.random.default_rng(7)
    values = np.concatenate([
        [0.0, -0.0, -4e-7, -5e-7, -5.000001e-7, -1e-6, -9.9999e-7, 4e-7, np.nan, np.inf,
         -np.inf, 1e300, -1e-300, 123456.5, -0.0000015],
        rng.normal(0.0, 1e-6, 200), rng.normal(0.0, 1e4, 200)])
    for decimals in (6, 10):
        assert _fixed_column(values, decimals) == [_fixed(float(x), decimals) for x in values]
