"""Reconfigurable in daily life (issue 15): which seams of the two assembly plans stay
sewn (permanent), which open and close (switching), the connectors bought for the
switching ones (connectors), the steps from garment A to garment B and back (steps) and
the figures for the report (measures)."""
