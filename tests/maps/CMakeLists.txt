# tests for cmaps::maps
