# cmaps::maps (filled in by the maps area)
