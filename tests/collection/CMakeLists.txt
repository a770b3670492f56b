# tests for cmaps::collection
