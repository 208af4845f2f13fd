"""compare: the figures comparing Persson mean-field theory with the BEM, their data and the CLI.

Run ``python -m compare list`` / ``python -m compare make [IDS]``; from Python::

    from compare import RunConfig, make_figures
    report = make_figures(["Eeff"], RunConfig(mode="quick"))
    print(report.table())
"""
from .config import RunConfig
from .registry import FIGURES, figure_ids, load_figure
from .runner import BuildReport, FigureOutcome, make_figures
