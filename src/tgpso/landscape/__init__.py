"""The reward landscape of a terrain, one feature in one package: a full grid over the gait
box, its local maxima, a bounded local polish to a reference optimum, numerical error bars at
the optimum, slices through it, and the soil optimum's sensitivity band.

- ``folder``      ``run_landscape``: owns a landscape folder (config check, resume, files);
- ``config``      the frozen ``LandscapeConfig`` and the data file's columns;
- ``run``         the work on the data file: the grid in chunks, the polish, the summary;
- ``polish``      the bounded Nelder-Mead with an exact budget of simulations;
- ``numerics``    the optimum at half the time step and on exact rock;
- ``maxima``      local maxima of a grid (plateaus counted once);
- ``figures``     slices through the optimum, each method's best gaits marked;
- ``sensitivity`` and ``sensitivity_run``: ``tgpso sensitivity``, the soil optimum re-polished
  under the unmeasured soil and robot parameters.

The folder's layout and reader are ``tgpso.analysis.landscape_load`` and each run's gap to the
optimum is ``tgpso.analysis.statistics.gaps``: the comparison's report reads them, and
``analysis`` sits below this package.  Import the modules themselves (this face is empty, so
that reading a folder does not load the simulator).
"""
