# tests for cmaps::sync
