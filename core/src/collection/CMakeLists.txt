# cmaps::collection (filled in by the collection area)
