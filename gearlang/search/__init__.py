"""Design search: tooth counts (and any searched parameter) found, not only checked.

compile.py closes the train once with its searched parameters as symbols (the analysis'
own closed forms and assembly conditions); kernels.py turns them into numpy and exact
functions; engine.py prunes chunks of the space with the first (bounds.py gives the
innermost count the interval its linear margins, equations and tolerances leave, as a
hand-written loop's range() does) and decides the survivors with the second (integers.py:
in Python ints when the values are whole); run.py schedules the chunks (in-process or
Dask), ranks the solutions (one objective, or Pareto fronts) and re-verifies each kept one
with the full analysis (deny.py: `--deny warnings` / `--deny CODE` drops a design whose
analysis gives such a warning); output.py writes JSON, CSV and filled-in `.gear` files;
shift.py lists a train's shift combinations (`gearlang states`).
"""
