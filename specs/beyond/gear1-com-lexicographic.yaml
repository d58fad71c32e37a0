# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Gear 1, CoM: the lexicographic objective with F = 0.5 (docs/beyond.md). The weighted plan first
# (r+* 14.87 mm, r-* 1.42 mm), then r-* maximised with r+* held at half of 14.87 mm: the plan has
# r+* 7.43 mm and r-* 2.78 mm, above the paper's 3.43 / 2.70 mm on both.
pivotspec: 1
extends: ../base/gear1.yaml
name: gear1-com-lexicographic
description: gear1, bilevel CoM, lexicographic with r+* held at 0.5 x its optimum
robustness: {uncertainty: com, objective: lexicographic, primary_fraction: 0.5}
