"""Figures, as PNG files drawn with matplotlib's object API on the Agg canvas (no display, the
caller's pyplot backend untouched): ``comparison`` the paper's figures of a comparison folder,
``soil`` the bevameter's curves, ``course`` a walk over mixed ground.  These modules and
``tgpso.landscape.figures`` import matplotlib; their callers import them only to draw.

Figures read ``analysis`` (the readers, the paper's values) and ``analysis.statistics``, never
``analysis.report``.
"""
