"""The generic HTML page builder (plugcal.report.html) and the figure functions."""

import numpy as np
import pandas as pd
import pytest

from plugcal.report import figures
from plugcal.report.html import Page, comparison_frame, format_value


def test_page_is_self_contained_and_escaped(tmp_path):
    page = Page("Title <x>", subtitle="sub")
    page.note("careful", "warning")
    sec = page.section("Tables")
    sec.table(pd.DataFrame({"a": [1.23456789, np.nan], "b": ["<b>", None]}), caption="cap", digits=3)
    sec.figure(figures.pareto_chart(["A", "B"], [3.0, -1.0], 2.262), caption="pareto")
    sec.section("Sub").pre("y = 1 + 2*x")
    html = page.render()
    assert "&lt;b&gt;" in html and "Title &lt;x&gt;" in html
    assert "data:image/png;base64," in html and "<link" not in html and "src=\"http" not in html
    assert "1.23" in html and "<h3>Sub</h3>" in html
    path = page.write(tmp_path / "p.html")
    assert path.read_text() == html


def test_comparison_frame():
    paper = pd.DataFrame({"Source": ["A", "B"], "SS": [1.0, 2.0]})
    ours = pd.DataFrame({"Source": ["A", "B"], "SS": [1.0004, 2.1]})
    f = comparison_frame(paper, ours, "Source", ["SS"], atol=0.0005)
    assert list(f.columns) == ["Source", "SS (paper)", "SS (ours)", "agrees"] and f["agrees"].tolist() == [True, False]


def test_format_value():
    assert format_value(None) == "" and format_value(float("nan")) == ""
    assert format_value(1.5e-14, 4) == "1.500e-14" and format_value(7.3e6, 4) == "7.300e+06"
    assert format_value(True) == "yes" and format_value(3) == "3"
    # 10**digits .. 1e6: whole numbers, not "6.396e+04"
    assert format_value(63957.0, 4) == "63957" and format_value(9999.4, 4) == "9999"
    assert format_value(12345.6, 4) == "12346" and format_value(-2.5e5, 4) == "-250000"


def test_table_keeps_integer_columns_beside_floats():
    page = Page("t")
    frame = pd.DataFrame({"block_seed": [20230618, 20230619], "max_force_n": [4.95912, 4.4812],
                          "bonds": [18419.0, np.nan]})
    page.section("s").table(frame, formats={"bonds": ".0f"})
    html = page.render()
    assert "20230618" in html and "2.023e+07" not in html
    assert "4.959" in html and "18419" in html


def test_figures_return_png(paper):
    from plugcal.stats.quadratic import fit_quadratic

    m = fit_quadratic(paper.bbd_runs(), ["X2", "X3", "X6"], "F", levels=paper.bbd_levels(), data_units="coded")
    pngs = [png for _, png in figures.response_surfaces(m, n=11)]
    pngs.append(figures.level_set_contours(m, 4.633, [0, 0, 0], n=21))
    pngs.append(figures.ascent_path_chart([1, 2, 3], [50, 10, 20], best=2, responses=[1, 4, 5], target=4.6))
    pngs.append(figures.verification_chart([4.6, 4.7, 4.8], 4.633, physical_sd=0.2))
    pngs.append(figures.response_surfaces(m, n=9, kind="surface")[0][1])
    assert len(pngs) == 7 and all(p[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)


def test_report_surfaces_are_drawn_in_display_units(monkeypatch):
    """The calibration report's surfaces: X1 from 1.1 to 1.5 mm and X2 in 10^6 N/m^3 on
    the axes, not SI values scaled the wrong way (1.1e-6 "mm" was printed once)."""
    from plugcal.doe.coding import FactorLevels
    from plugcal.report.calibration import surface_axes
    from plugcal.stats.quadratic import fit_quadratic

    levels = FactorLevels(names=("X1", "X2"), low=(1.1e-3, 2.0e6), high=(1.5e-3, 7.0e6))
    coded = np.array([[a, b] for a in (-1, 0, 1) for b in (-1, 0, 1)], dtype=float)
    natural = levels.to_natural(coded)
    data = pd.DataFrame({"X1": natural[:, 0], "X2": natural[:, 1],
                         "F": 2 + coded[:, 0] + 0.5 * coded[:, 1] + 0.2 * coded[:, 0] ** 2})
    model = fit_quadratic(data, ["X1", "X2"], "F", levels=levels)
    drawn = []
    monkeypatch.setattr(figures, "_png", lambda fig: drawn.append(fig.axes[0]) or b"")
    scale, units = surface_axes(["X1", "X2"])
    figures.response_surfaces(model, display_scale=scale, units=units, n=5)
    (ax,) = drawn
    assert np.allclose(ax.get_xlim(), (1.1, 1.5)) and np.allclose(ax.get_ylim(), (2.0, 7.0))
    assert ax.get_xlabel() == "X1 [mm]" and ax.get_ylabel() == "X2 [x10^6 N/m^3]"


def test_level_set_slices_through_the_chosen_point_without_a_twin(paper, monkeypatch):
    from plugcal.stats.quadratic import fit_quadratic

    m = fit_quadratic(paper.bbd_runs(), ["X2", "X3", "X6"], "F", levels=paper.bbd_levels(), data_units="coded")
    drawn = []
    monkeypatch.setattr(figures, "_png", lambda fig: drawn.append(fig) or b"")
    figures.level_set_contours(m, 4.633, [0.2, -0.1, -0.01], n=11)
    figures.level_set_contours(m, 4.633, [0.2, -0.1, 0.5], [0.0, 0.0, 0.55], n=11)
    titles = [[ax.get_title() for ax in fig.axes if ax.get_title()] for fig in drawn]
    assert titles[0] == ["X6 = -1.00", "X6 = -0.01", "X6 = +1.00"]
    assert titles[1] == ["X6 = -1.00", "X6 = +0.00", "X6 = +0.50", "X6 = +0.55", "X6 = +1.00"]
    assert "x reference" not in drawn[0]._suptitle.get_text()
    assert "x reference" in drawn[1]._suptitle.get_text()


def test_paper_tables_are_shown_in_the_units_of_ours(paper):
    from plugcal.report.calibration import _paper_display

    t5 = _paper_display(paper.table5)
    assert list(t5["X2 [x10^6 N/m^3]"]) == pytest.approx([0.9, 2.5, 4.1, 5.7, 7.3, 8.9])
    assert list(t5["X6 [mm]"]) == pytest.approx([1.1, 1.3, 1.5, 1.7, 1.9, 2.1])
    t6 = _paper_display(paper.table6).set_index("coded_level")
    assert t6.loc[0, "X3 [x10^6 N/m^3]"] == pytest.approx(7.3) and t6.loc[1, "X6 [mm]"] == pytest.approx(2.1)


def test_ranked_solutions_in_display_units():
    from plugcal.report.calibration import solutions_table

    raw = pd.DataFrame({"Number": [1], "X1": [-0.15], "X5": [0.2], "X1_natural": [1.33e-3],
                        "X5_natural": [2330.0], "predicted": [4.633]})
    t = solutions_table(raw, ["X1", "X5"])
    assert list(t.columns) == ["Number", "X1 (coded)", "X5 (coded)", "X1 [mm]", "X5 [Pa]", "predicted"]
    assert t["X1 [mm]"].iloc[0] == pytest.approx(1.33) and t["X5 [Pa]"].iloc[0] == 2330.0
    assert raw["X1_natural"].iloc[0] == 1.33e-3          # the input is not modified
