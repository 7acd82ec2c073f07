"""File > Export templates: the export dialog, then writing the chosen formats in a worker.

The dialog's folder and paper are remembered in QSettings; the paths are checked before
the worker starts, so a bad folder is told at once and not as a failed task.
"""

from __future__ import annotations

from pathlib import Path
from typing import List

from engine.errors import OutputError
from engine.export import FORMATS, ExportOptions, export_design
from engine.progress import SubProgress, check

from .error_dialog import show_error
from .export_dialog import ExportDialog, output_paths
from .recent import last_folder


class ExportRunner:
    def __init__(self, window):
        self.w = window

    def ask_export(self) -> None:
        w = self.w
        design = w.document.design
        if design is None or not design.panels:
            return
        # The last export folder; before any export, the designs' folder (not the program's).
        folder = str(w.qsettings.value("export/folder", "") or "") or last_folder(w.qsettings, "designs")
        dialog = ExportDialog(FORMATS, folder, w, design=design, units=w.display_units)
        w.export_dialog = dialog
        paper = str(w.qsettings.value("export/paper", "a4") or "a4")
        if dialog.paper.findData(paper) >= 0:
            dialog.set_paper(paper)
        accepted = dialog.exec() == ExportDialog.DialogCode.Accepted
        w.export_dialog = None
        choice = (dialog.choice(), dialog.paper.currentData()) if accepted else None
        # a child of the window: without this every export would keep its dialog, with the
        # design it was opened on and its page preview, until the window closes
        dialog.deleteLater()
        if choice is not None:
            (folder, formats, options), paper = choice
            w.qsettings.setValue("export/folder", folder)
            w.qsettings.setValue("export/paper", paper)
            w.export(folder, formats, options=options)

    def export(self, folder: str, formats: List[str], paper: str = "a4", options=None) -> None:
        w = self.w
        design = w.document.design
        if design is None or w.runner.busy():
            return
        name = Path(w.document.path()).stem.replace(".json", "") if w.document.path() else "reconfig"
        paths = output_paths(folder, name, formats)
        options = options if options is not None else ExportOptions(paper=paper)
        if not paths:
            w.statusBar().showMessage("Nothing to export: no format chosen.", 5000)
            return
        from engine.files.output_paths import check_output_file, check_output_folder

        try:  # before the worker starts: a bad folder is told at once, not as a failed job
            check_output_folder(folder, "the export folder")
            for path in paths.values():
                check_output_file(path, "the export")
        except OutputError as exc:
            show_error(w, "Cannot export", str(exc))
            return

        def job(progress, cancel):
            options.validate()  # a plain message before any file is written
            Path(folder).mkdir(parents=True, exist_ok=True)
            results = []
            for i, (fmt, path) in enumerate(paths.items()):
                check(cancel)
                progress(i / len(paths), f"writing {Path(path).name}")
                # the marker nests for options.marker_seconds: its progress and cancel pass through
                part = SubProgress(progress, i / len(paths), (i + 1) / len(paths), f"{Path(path).name}: ")
                results.append(export_design(design, fmt, path, options, progress=part, cancel=cancel))
            progress(1.0, "done")
            return results

        def done(results) -> None:
            for r in results:
                files = ", ".join(getattr(r, "paths", []) or [])
                notes = "; ".join(getattr(r, "notes", []) or [])
                pages = f", {r.pages} page(s)" if getattr(r, "pages", 0) else ""
                w.log.log(f"exported {getattr(r, 'fmt', '?')}: {files}{pages}" + (f" ({notes})" if notes else ""))
            w.notes.confirm(f"Exported {len(results)} file(s) to {folder}")

        w.runner.run("Export", job, done)
