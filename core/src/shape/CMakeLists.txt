# cmaps::shape (filled in by the shape area)
