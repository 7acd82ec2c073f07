"""Notes in the status bar that must stay readable: confirmations and the autosave time.

Qt's status bar message is one line that every hover and every autosave replaced, so
"Exported 3 files to ..." vanished at once. Confirmations (saved, exported) get a label
of their own that keeps its text for NOTICE_MS or until the next confirmation; the
autosave has another small label that only says when it last saved.
"""

from __future__ import annotations

import time

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtWidgets import QLabel, QStatusBar

NOTICE_MS = 20_000
NOTICE_WIDTH = 360


class StatusNotes(QObject):
    def __init__(self, bar: QStatusBar, parent=None):
        super().__init__(parent)
        self.notice = QLabel()
        self.notice.setObjectName("noticeLabel")
        self.notice.setStyleSheet("color: #1d5a1d; padding: 0 6px;")
        # A fixed size: changing the text of a fixed-size label does not re-lay out the
        # window (costly with OpenGL viewports); long texts are elided, whole in the tooltip.
        self.notice.setFixedSize(NOTICE_WIDTH, bar.fontMetrics().height() + 4)
        self.notice.hide()
        self.autosave = QLabel()
        self.autosave.setObjectName("autosaveLabel")
        self.autosave.setStyleSheet("color: #777777; padding: 0 6px;")
        self.autosave.hide()
        bar.addPermanentWidget(self.notice)
        bar.addPermanentWidget(self.autosave)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.timeout.connect(self.clear_notice)
        self.full_notice = ""

    def confirm(self, text: str, ms: int = NOTICE_MS) -> None:
        """Show a confirmation ("Saved ...", "Exported ...") that stays ``ms``."""
        self.full_notice = text
        room = self.notice.width() - 12
        self.notice.setText(self.notice.fontMetrics().elidedText(text, Qt.TextElideMode.ElideMiddle, room))
        self.notice.setToolTip(text)
        self.notice.show()
        self._timer.start(ms)

    def clear_notice(self) -> None:
        self.full_notice = ""
        self.notice.clear()
        self.notice.hide()

    def autosaved(self, path: str) -> None:
        self.autosave.setText(f"Autosaved {time.strftime('%H:%M')}")
        self.autosave.setToolTip(f"Unsaved work is kept in {path} in case the program stops; "
                                 "File > Save design saves it for good.")
        self.autosave.show()
