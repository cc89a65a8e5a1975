"""The table and the plots without a cluster: flattening a summary, assembling parts of
ok and failed launches with different columns, the map's cells against pandas'
groupby, the exceedance curve against its definition, and `drake-launch sweep-plot`
writing PNGs that decode (Pillow) at the figure's size."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from drake_launch.cli import main
from drake_launch.sweep import load_sweep, read_results
from drake_launch.sweep import table as tbl
from drake_launch.sweep.plots import exceedance_curves, grid_cells
from tests.sweep.conftest import refused_sweep, write_sweep


def test_flatten_joins_dicts_and_splits_lists():
    s = {"a": {"b": 1.5, "c": {"d": np.float64(2.0)}}, "v": [1.0, 2.0, 3.0], "n": None,
         "seats": [{"name": "fwd", "ratio": 0.5}, {"name": "aft", "ratio": 0.7}],
         "flag": np.bool_(True), "m": np.arange(4).reshape(2, 2)}
    f = tbl.flatten(s)
    assert f == {"a.b": 1.5, "a.c.d": 2.0, "v[0]": 1.0, "v[1]": 2.0, "v[2]": 3.0, "n": None,
                 "seats[0].name": "fwd", "seats[0].ratio": 0.5, "seats[1].name": "aft",
                 "seats[1].ratio": 0.7, "flag": True, "m[0][0]": 0, "m[0][1]": 1,
                 "m[1][0]": 2, "m[1][1]": 3}
    assert type(f["a.c.d"]) is float and type(f["flag"]) is bool
    # An outcome named like another column of the row is kept under summary.<name>.
    assert tbl.outcome_columns({"seed": 3, "x": 1}, {"seed"}) == {"summary.seed": 3, "x": 1}


HS = (1.0, 2.0, 3.0)
TP = (6.0, 9.0)
SEEDS = (0, 1, 2, 3)


@pytest.fixture
def fake_sweep(tmp_path):
    """A 3 x 2 grid with 4 seeds whose rows are written through the real part files; the
    outcome is a known function, one launch diverged and one failed."""
    path = write_sweep(tmp_path, "grid:\n  waves.spectrum.hs: [1.0, 2.0, 3.0]\n"
                       "  waves.spectrum.tp: [6.0, 9.0]\nseeds: [0, 1, 2, 3]\n")
    sw = load_sweep(path)
    out = tmp_path / "out"
    tbl.write_manifest(out, sw.manifest())
    rng = np.random.default_rng(5)
    for launch in sw.launches:
        hs, tp = launch.params["waves.spectrum.hs"], launch.params["waves.spectrum.tp"]
        value = 0.3 * hs + 0.05 * tp + 0.1 * rng.random()
        if (hs, tp, launch.seed) == (3.0, 9.0, 2):
            status, reason, summary = "diverged", "simulation diverged at t = 3 s", None
        elif (hs, tp, launch.seed) == (1.0, 6.0, 0):
            status, reason, summary = "failed", "RuntimeError: boom", None
        else:
            status, reason = "ok", ""
            summary = {"peak_specific_force_g": {"value_g": value, "time": 1.0},
                       "occupants": {"governing": {"seat": 2, "ratio": 0.8 * value,
                                                   "criterion": "combined_acceleration_ratio"}},
                       "water_entry_time": None, "velocity": [value, 0.0, -1.0],
                       "still_on_ramp": False}
        tbl.write_part(out, tbl.make_row(launch, tbl.params_flat(launch), status, reason,
                                         summary, 0.1, "here:1", 0.0, None))
    return sw, out


def test_assembled_table_unifies_the_parts(fake_sweep):
    sw, out = fake_sweep
    t = tbl.assemble(out, sw.manifest(), [x.launch_id for x in sw.launches])
    df = t.to_pandas()
    assert len(df) == 24 and df.launch_index.tolist() == list(range(24))
    assert list(df.columns[:7]) == [*tbl.FRONT, "waves.spectrum.hs", "waves.spectrum.tp"]
    assert df["peak_specific_force_g.value_g"].dtype == np.float64
    assert df["water_entry_time"].dtype == np.float64  # null everywhere -> float64
    assert df["velocity[2]"].tolist().count(-1.0) == 22
    assert df["peak_specific_force_g.value_g"].isna().sum() == 2
    assert json.loads(t.schema.metadata[tbl.METADATA_KEY])["sweep_hash"] == sw.sweep_hash


def test_map_cells_and_exceedance_follow_their_definitions(fake_sweep):
    sw, out = fake_sweep
    df, manifest = read_results(out)
    assert manifest["complete"] and len(df) == 24  # from the parts: no table written yet
    xs, ys, Z, counts = grid_cells(df, "waves.spectrum.hs", "waves.spectrum.tp",
                                   "peak_specific_force_g.value_g", "max")
    ref = (df[df.status == "ok"].groupby(["waves.spectrum.tp", "waves.spectrum.hs"])
           ["peak_specific_force_g.value_g"].max().unstack())
    np.testing.assert_array_equal(xs, HS)
    np.testing.assert_array_equal(ys, TP)
    np.testing.assert_array_equal(Z, ref.to_numpy())
    assert counts["diverged"][1, 2] == 1 and counts["diverged"].sum() == 1
    assert counts["failed"][0, 0] == 1 and counts["ok"].sum() == 22
    # P(X > x) of 4 values: 1 left of the smallest, then 3/4, 2/4, 1/4, 0 at each value.
    x, p = exceedance_curves(np.array([0.4, np.nan, 0.1, 0.3, 0.2]))
    np.testing.assert_array_equal(x, [0.1, 0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(p, [1.0, 0.75, 0.5, 0.25, 0.0])


def test_default_outcome_is_the_governing_criterion_ratio():
    from drake_launch.sweep.plots import DEFAULT_OUTCOME, default_limit

    assert DEFAULT_OUTCOME == "occupants.governing.ratio"
    assert default_limit(DEFAULT_OUTCOME) == 1.0
    assert default_limit("occupants.seats[0].dynamic_response_z_ratio") == 1.0
    assert default_limit("peak_specific_force_g.value_g") is None


@pytest.mark.parametrize("args,tag", [
    ([], "occupants.governing.ratio"),  # the default: the worst criterion ratio, limit 1
    (["--color", "peak_specific_force_g.value_g", "--limit", "1.0"],
     "peak_specific_force_g.value_g")])
def test_sweep_plot_writes_pngs_that_decode(fake_sweep, capsys, args, tag):
    _, out = fake_sweep
    assert main(["sweep-plot", str(out), *args]) == 0
    for name in (f"operability_map_{tag}.png", f"exceedance_{tag}.png",
                 f"parameters_{tag}.png"):
        data = (out / name).read_bytes()
        assert len(data) > 20_000, name  # a drawn figure, not an empty canvas
        im = Image.open(io.BytesIO(data))
        im.load()
        assert im.format == "PNG"
        if name.startswith(("operability", "exceedance")):
            assert im.size == (960, 660)  # 8 x 5.5 in at 120 dpi
        # Not a blank image: many distinct colours (the colour map, hatches, text).
        assert len(im.convert("RGB").getcolors(1 << 20)) > 50
    assert main(["sweep-plot", str(out), "--color", "no_such_outcome"]) == 2
    assert "no_such_outcome" in capsys.readouterr().err
    assert main(["sweep-plot", str(out / "nowhere")]) == 2


def test_read_results_needs_a_sweep_folder(tmp_path):
    from drake_launch.errors import DrakeLaunchError

    with pytest.raises(DrakeLaunchError, match="not a sweep folder"):
        read_results(tmp_path)


def _pngs(folder):
    return sorted(p for p in folder.rglob("*.png"))


@pytest.mark.parametrize("args,words", [
    (["--limit", "nan"], "--limit nan: expected a finite number"),
    (["--limit", "inf"], "--limit inf: expected a finite number"),
    (["--limit=-inf"], "--limit -inf: expected a finite number"),
    (["--x", "nope"], "--x nope: no column 'nope' in the table; swept keys: "
                      "waves.spectrum.hs, waves.spectrum.tp"),
    (["--y", "nope"], "--y nope: no column 'nope'"),
    (["--x", "worker"], "--x worker: not a numeric column"),
    (["--x", "waves.spectrum.hs", "--y", "waves.spectrum.hs"], "--y waves.spectrum.hs: the "
                                                               "same key as --x"),
    (["--group", "waves.spectrum.hs,nope"], "--group nope: no column 'nope'"),
    (["--color", "nope"], "--color nope: no column 'nope' in the table; numeric columns"),
    (["--out", "{out}/results.parquet"], "--out {out}/results.parquet: exists and is not a "
                                         "folder"),
    (["--out", "/dev/null"], "--out /dev/null: exists and is not a folder"),
    (["--out", "{out}/sweep.json/sub"], "--out {out}/sweep.json/sub: {out}/sweep.json is not "
                                        "a folder"),
    (["--out", "/proc/no_such_folder"], "--out /proc/no_such_folder: cannot write there"),
])
def test_sweep_plot_refuses_bad_flags_naming_them(fake_sweep, capsys, args, words):
    """Exit 2 and one line naming the flag (was: an internal error for a bad --out, nan
    or inf accepted as --limit, no flag named for --x, --y, --group, --color); no PNG
    written anywhere."""
    if "/proc" in args[-1] and not Path("/proc/self").is_dir():
        pytest.skip("needs Linux's /proc")
    _, out = fake_sweep
    tbl.write_table(out, tbl.assemble(out, read_results(out)[1]))
    args = [a.replace("{out}", str(out)) for a in args]
    assert main(["sweep-plot", str(out), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words.replace("{out}", str(out)) in err, err
    assert _pngs(out.parent) == []


def test_sweep_plot_of_a_damaged_or_foreign_folder_exits_2(fake_sweep, tmp_path, capsys):
    _, out = fake_sweep
    table = out / "results.parquet"
    tbl.write_table(out, tbl.assemble(out, read_results(out)[1]))
    table.write_bytes(table.read_bytes()[:100])  # truncated
    assert main(["sweep-plot", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert f"{table}: not a readable sweep table" in err and len(err.splitlines()) == 1
    table.unlink()
    (out / "sweep.json").write_text("{")  # truncated; the parts are read with it
    assert main(["sweep-plot", str(out)]) == 2
    assert f"{out / 'sweep.json'}: not a sweep manifest" in capsys.readouterr().err
    (tmp_path / "afile").write_text("x")
    assert main(["sweep-plot", str(tmp_path / "afile")]) == 2
    assert "afile: is a file, not a sweep folder" in capsys.readouterr().err
    assert _pngs(tmp_path) == []


def test_sweep_plot_of_a_sweep_without_an_ok_launch_says_so(tmp_path, capsys):
    _, _, out = refused_sweep(tmp_path, "grid:\n  contact.friction: [0.03, 0.06]\n")
    assert main(["sweep-plot", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert f"{out}: no launch finished ok (2 bad input)" in err and len(err.splitlines()) == 1
    assert _pngs(tmp_path) == []
