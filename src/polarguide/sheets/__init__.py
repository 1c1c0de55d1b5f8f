"""Printed polar sheets for the operating manual (A4 vector PDF) and the bridge page's print view."""

from polarguide.sheets.manual import ManualResult, make_manual, make_sheet_png, sheet_figures
from polarguide.sheets.polar import draw_polar, polar_cells
from polarguide.sheets.selection import Selection, SheetsInputError, select
from polarguide.sheets.view import view_pdf

__all__ = ["ManualResult", "Selection", "SheetsInputError", "draw_polar", "make_manual",
           "make_sheet_png", "polar_cells", "select", "sheet_figures", "view_pdf"]
