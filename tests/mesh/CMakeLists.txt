# tests for cmaps::mesh
