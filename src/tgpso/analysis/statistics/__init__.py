"""Numbers from a comparison: the paper's tables (``tables``), hypothesis tests
(``inference``, ``stats``), convergence (``convergence``), re-seeding (``reseeding``) and each
run's gap to a landscape's optimum (``gaps``).  No prose and no figures: these modules import
``analysis``'s readers and each other only, never ``analysis.figures`` or ``analysis.report``.
"""
