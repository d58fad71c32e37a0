pivotspec: 1
name: alias-cycle
object: &part
  shape: box
  inside: *part
