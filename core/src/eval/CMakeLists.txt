# cmaps::eval (filled in by the eval area)
