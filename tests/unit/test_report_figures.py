"""Figures: labelled axes in the paper's notation, log axes, t0 and switches marked, 200 dpi
PNG, vector PDF, deterministic bytes, plant names never read as mathtext."""

from __future__ import annotations

import functools
import struct
from pathlib import Path

import pytest

from certify.figures.export import PNG_DPI, new_figure
from certify.figures.trajectory import (
    closed_loop_figure,
    closed_loop_png,
    figure_bytes,
    mu_panel,
    norm_panel,
    states_panel,
)
from certify.laws.registry import Law
from certify.simulate.constants import from_theorem
from certify.simulate.from_plant import simulate_plant
from certify.simulate.run import Trajectories
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]


@functools.lru_cache(maxsize=1)
def _traj() -> tuple[Trajectories, float]:
    plant = read_plant(str(ROOT / "examples" / "paper_theorem1_holds.json"))
    c = from_theorem(plant)
    return simulate_plant(plant, Law.SWITCHED_STATE, constants=c, horizon=20.0), c.M * c.Mbar


def _png_size_and_dpi(png: bytes) -> tuple[int, int, float]:
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", png[16:24])
    i = png.find(b"pHYs")
    ppm = struct.unpack(">I", png[i + 4:i + 8])[0]
    return w, h, ppm * 0.0254


def test_panels_are_labelled_log_where_needed_and_mark_t0_and_switches() -> None:
    tr, line = _traj()
    fig, (a, b, c) = new_figure(3)
    norm_panel(a, tr, 0, line)
    mu_panel(b, tr)
    states_panel(c, tr)
    for ax in (a, b, c):
        assert ax.get_xlabel() == r"time $t$ (s)" and ax.get_ylabel()
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert any(s.startswith("$t_0 = ") for s in labels)
        assert any(s.startswith("switches of $\\mu$") for s in labels)
    assert a.get_yscale() == "log" and b.get_yscale() == "log"
    assert r"$\mu(t)\, M\, \overline{M}$" in [t.get_text() for t in a.get_legend().get_texts()]


def test_png_is_200_dpi_at_single_column_width_and_deterministic() -> None:
    tr, line = _traj()
    png = figure_bytes("norm", tr, vector=False, mbar_line=line)
    w, _, dpi = _png_size_and_dpi(png)
    assert abs(dpi - PNG_DPI) < 1  # pHYs stores pixels per metre (integer): rounding only
    assert w == round(3.5 * PNG_DPI)
    assert png == figure_bytes("norm", tr, vector=False, mbar_line=line)


def test_pdf_is_vector_and_deterministic() -> None:
    tr, _ = _traj()
    pdf = figure_bytes("states", tr, vector=True)
    assert pdf.startswith(b"%PDF") and b"/Subtype /Image" not in pdf
    assert pdf == figure_bytes("states", tr, vector=True)


def test_simulate_plot_figure_has_both_panels_labelled() -> None:
    tr, line = _traj()
    fig = closed_loop_figure(tr, "t", 0, line)
    assert [ax.get_ylabel() != "" for ax in fig.axes] == [True, True]
    png = closed_loop_png(tr, "t", 0, line)
    assert _png_size_and_dpi(png)[2] == pytest.approx(PNG_DPI, abs=1)


def test_a_plant_name_with_dollars_is_plain_text() -> None:
    tr, line = _traj()
    fig = closed_loop_figure(tr, r"bad $\frac{ name", 0, line)
    assert fig._suptitle.get_text() == r"bad \$\frac{ name"
    assert closed_loop_png(tr, r"bad $\frac{ name", 0, line)[:4] == b"\x89PNG"


def test_unknown_kind_is_refused() -> None:
    tr, _ = _traj()
    with pytest.raises(ValueError, match="unknown figure kind"):
        figure_bytes("nope", tr, vector=False)




def test_states_blowing_up_get_a_symlog_axis() -> None:
    tr, _ = _traj()
    import dataclasses

    import numpy as np

    grow = np.exp(tr.t)[None, :, None] * tr.X  # e^20 ~ 5e8: decades above the start
    big = dataclasses.replace(tr, X=grow, U=tr.U * np.exp(tr.t)[None, :])
    fig, (ax,) = new_figure(1)
    states_panel(ax, big)
    assert ax.get_yscale() == "symlog" and "symlog" in ax.get_ylabel()
    fig2, (ax2,) = new_figure(1)
    flat = dataclasses.replace(tr, X=np.clip(tr.X, -10, 10), U=np.clip(tr.U, -10, 10))
    states_panel(ax2, flat)
    assert ax2.get_yscale() == "linear"
