# No wind anywhere (the default of every planner and simulator).
description: calm air
type: calm
