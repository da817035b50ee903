"""granular: a DEM library for vibrated granular mixtures, from Python.

granular.study holds the study tools (`python3 -m granular.study --help`).
"""
