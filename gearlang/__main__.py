"""`python -m gearlang ...`: the same as the `gearlang` command (handy in a checkout)."""

from gearlang.cli import run

raise SystemExit(run())
