# cmaps::sync (filled in by the sync area)
