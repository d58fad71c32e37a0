pivotspec: 1
name: tabs
task:
	horizon: 60
