"""pivotspec: robust pivoting manipulation by bilevel optimisation of frictional stability margins.

Stages (one folder each, imports pointing one way): spec -> compile -> solve -> check ->
replay/report, with `mechanics` a leaf they all use and `cli` on top.
"""

__version__ = "0.1.0"
