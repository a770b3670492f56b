# tests for cmaps::shape
