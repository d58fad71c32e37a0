pivotspec: 1
name: alias-deep
# each anchor wraps the one before in 12 lists: 3 of them nest 36 levels deep
a1: &a1 [[[[[[[[[[[[1]]]]]]]]]]]]
a2: &a2 [[[[[[[[[[[[*a1]]]]]]]]]]]]
a3: &a3 [[[[[[[[[[[[*a2]]]]]]]]]]]]
