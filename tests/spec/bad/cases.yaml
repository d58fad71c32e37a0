# The bad-spec corpus: file -> the line (and, where it differs, the file) an error must name,
# and a phrase its message must contain. tests/spec/test_bad_specs.py runs each through
# `pivotspec validate` and expects exit 2, that position, that phrase, and no traceback.
wrong-type.yaml: {line: 5, field: task.horizon, message: "expected a valid integer"}
missing-name.yaml: {line: 1, field: name, message: "required field is missing"}
unknown-key.yaml: {line: 9, field: object.colour, message: "unknown field 'colour'"}
negative-length.yaml: {line: 5, field: object.length, message: "greater than 0"}
zero-mass.yaml: {line: 6, field: object.mass, message: "greater than 0"}
nan.yaml: {line: 6, field: object.mass, message: "finite"}
inf.yaml: {line: 5, field: task.dt, message: "finite"}
wrong-dimension.yaml: {line: 7, field: object.length, message: "cannot read '3 kg'; expected a length"}
unknown-unit.yaml: {line: 6, field: object.mass, message: "cannot read '140 grm'; expected a mass"}
empty.yaml: {line: 1, message: "file is empty"}
tabs.yaml: {line: 4, message: "YAML syntax error"}
duplicate-key.yaml: {line: 8, field: object.mass, message: "duplicate key 'mass' (first defined at line 6)"}
deep-nesting.yaml: {line: 3, message: "nesting deeper than 32 levels"}
alias-bomb.yaml: {line: 7, field: e, message: "too many nodes"}
alias-cycle.yaml: {line: 5, field: object.inside, message: "refers to a node that contains it (a cycle)"}
alias-deep.yaml: {line: 6, field: a3, message: "nesting deeper than 32 levels through YAML aliases"}
extends-cycle-a.yaml: {line: 2, file: extends-cycle-b.yaml, field: extends, message: "'extends' cycle"}
extends-missing.yaml: {line: 3, field: extends, message: "not found"}
sweep-unknown-field.yaml: {line: 6, field: sweep.object.colour, message: "does not exist"}
missing-version.yaml: {line: 1, field: pivotspec, message: "missing the version field"}
wrong-version.yaml: {line: 1, field: pivotspec, message: "expected 1"}
bad-shape.yaml: {line: 4, field: object, message: "unknown shape; expected 'box' or 'peg'"}
peg-narrow-at-wall.yaml: {line: 7, field: object.rectangles, message: "must be the widest"}
friction-out-of-range.yaml: {line: 5, field: contacts.wall.mu, message: "less than or equal to 2"}
com-mu-b.yaml: {line: 5, field: contacts.floor.mu, message: "mu_B < 1"}
start-infeasible.yaml: {line: 5, field: task.start.p_y, message: "static equilibrium"}
goal-unreachable.yaml: {line: 6, field: task.limits.omega_max, message: "reachable"}
bad-uncertainty.yaml: {line: 5, field: robustness.uncertainty, message: "expected 'none', 'mass', 'com' or 'friction'"}
yaml-syntax.yaml: {line: 5, message: "YAML syntax error"}
not-a-mapping.yaml: {line: 1, message: "expected a mapping"}
margin-knots-range.yaml: {line: 5, field: robustness.margin_knots, message: "0 <= first <= last <= N = 60"}
bool-quantity.yaml: {line: 6, field: object.mass, message: "expected a mass"}
sweep-bad-value.yaml: {line: 5, field: object.mass, message: "greater than 0"}
yaml-number-as-text.yaml: {line: 5, field: contacts.finger.mu, message: "YAML reads 1e-1 as text, not a number: write 0.1 or 1.0e-1"}
sweep-too-many.yaml: {line: 5, field: sweep, message: "expands to 1000 x 1000 x 1000 = 1000000000 variants; at most 10000"}
multi-document.yaml: {line: 4, message: "expected a single document"}
bad-name.yaml: {line: 3, field: name, message: "expected a string matching the pattern"}
python-tag.yaml: {line: 4, field: description, message: "unsupported YAML tag"}
p-y-off-face.yaml: {line: 6, field: task.start.p_y, message: "a finger position on the far face"}
extends-bad-base.yaml: {line: 3, file: bad-base.base.yaml, field: object.depth, message: "greater than 0"}
merge-key.yaml: {line: 6, message: "merge keys"}
quantity-wrong-type.yaml: {line: 6, field: object.mass, message: "expected a mass"}
start-force-limits.yaml: {line: 5, field: task.limits, message: "force limits that admit a static equilibrium at the start state"}
unknown-solver.yaml: {line: 4, field: solver, message: "the name of a solver profile in solvers/"}
unit-power-expression.yaml: {line: 5, field: object.mass, message: "cannot read '2**3 g'; expected a mass"}
unit-sum-expression.yaml: {line: 5, field: object.mass, message: "cannot read '140 g + 10 g'; expected a mass"}
bare-unit.yaml: {line: 5, field: object.mass, message: "cannot read 'g'; expected a mass"}
string-integer.yaml: {line: 5, field: task.horizon, message: "expected a valid integer"}
theta-bare-degrees.yaml: {line: 5, field: task.goal.theta, message: "bare numbers are radians: write 90 deg"}
string-number-no-unit.yaml: {line: 5, field: contacts.wall.mu, message: "expected a valid number"}
mass-huge.yaml: {line: 5, field: object.mass, message: "less than or equal to 1000 kg"}
finger-mu-zero.yaml: {line: 5, field: contacts.finger.mu, message: "raise the finger's mu_P or lower the wall's mu_A"}
goal-below-start.yaml: {line: 6, field: task.goal.theta, message: "a goal angle above the start angle 1.047 rad"}
friction-mu-a-zero.yaml: {line: 5, field: contacts.wall.mu, message: "the friction LPs' cap delta_max defaults to mu_A"}
int-huge.yaml: {line: 5, field: object.mass, message: "expected a finite mass"}
timestamp-invalid.yaml: {line: 5, field: description, message: "cannot read '2001-13-45' as a YAML timestamp (month must be in 1..12); quote it to write text"}
extends-nul.yaml: {line: 4, field: extends, message: "cannot open base spec 'base\\x00.yaml': embedded null byte"}
extends-name-too-long.yaml: {line: 3, field: extends, message: "File name too long"}
length-tiny.yaml: {line: 5, field: object.length, message: "a CoM at least 2.23e-308 m from the wall face, the least length double precision holds in full"}
weight-tiny.yaml: {line: 5, field: object.mass, message: "a weight m |g| of at least 2.23e-308 N, the least double precision holds in full (the force limits' defaults divide by it) (got 1e-30 kg x 1e-300 m/s^2 = 0 N)"}
peg-tiny.yaml: {line: 5, field: object.rectangles, message: "a CoM at least 2.23e-308 m from the wall face"}
quantity-number-as-text.yaml: {line: 5, field: object.mass, message: "expected a mass: a number in kg or a number with a unit such as '140 g'; YAML reads 1e-1 as text, not a number: write 0.1 or 1.0e-1"}
quantity-quoted-number.yaml: {line: 5, field: object.mass, message: "expected a mass: a number in kg or a number with a unit such as '140 g'; YAML reads 0.1 as text, not a number: write 0.1"}
