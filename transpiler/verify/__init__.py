"""Render both sides of a conversion and compare them (issue 6)."""
