"""From a results folder to its report: ``writer`` (``write_report``, ``write_comparison``)
computes every table and figure and writes them, ``render`` the Markdown, ``findings`` and
``claims`` its sentences, ``notes`` the paragraphs about the protocol and other files of the
folder.  The top of the analysis: it may import ``analysis.statistics`` and
``analysis.figures``; neither imports it.
"""
