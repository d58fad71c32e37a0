description: reference controller, middle stiffness (floating 30 N/m, arm 300/30 N/m)
