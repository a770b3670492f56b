# cmaps::store (filled in by the store area)
