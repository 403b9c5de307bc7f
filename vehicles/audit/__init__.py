"""The audit: a solver for puzzle makers, searching the networks a level's rules accept.

``python main.py audit LEVEL`` (:mod:`.command`) draws networks within the level's rules
(:mod:`.space`, :mod:`.candidates`, :mod:`.params`, :mod:`.mutations`), runs each on the run
service to its goal's decision on every core (:mod:`.runs`, :mod:`.worker`, :mod:`.search`),
takes the reference solution apart (:mod:`.ablations`), moves its starts (:mod:`.robustness`)
and reports what it found (:mod:`.report`). :func:`.solver.audit_level` is the one entry for
every caller (the command line, ``campaign``, the puzzle maker). Headless; imports no pygame.
"""
